#pragma once
// Light directions for photometric capture: the paper's turntable, and the
// conditioning check every solver relies on.

#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace skg {

struct TurntableRig {
  int count = 8;
  double elevationDeg = 45.0;    // above the mold's plane
  double startAzimuthDeg = 0.0;  // 0 = light to the right (+x); counter-clockwise seen from the camera
  bool clockwise = false;
};

// Unit directions toward the light, image frame (x right, y up, z to camera).
std::vector<glm::vec3> turntableDirections(const TurntableRig& rig);

// Ratio of the smallest to the largest singular value of the stacked unit
// light directions: 0 when they are coplanar (or fewer than 3 distinct ones).
double lightConditioning(const std::vector<glm::vec3>& directions);
// Throws std::runtime_error naming the problem when the set cannot determine
// a normal: fewer than 3 lights, repeated or (nearly) coplanar directions.
void checkLightSet(const std::vector<glm::vec3>& directions, const std::vector<std::string>& names);

}  // namespace skg
