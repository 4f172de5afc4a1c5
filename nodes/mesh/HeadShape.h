#pragma once
// The default head's shape as a signed distance field: an adult head and neck
// to the top of the shoulders, sculpted from ellipsoids, round cones and
// spheres joined by smooth unions and carved by smooth subtractions. In metres,
// y up, facing +z; the eyes at about y = 0.011, the crown at 0.113, the chin
// at -0.10, the cut through the shoulders at y = kHeadCutY.
//
// Parts (what a point belongs to, from which group of primitives is nearest):
//   Head  the cranium and face: brow ridge, eye sockets with closed eyelids
//         over the eyeballs, nose with alae and nostrils, cheekbones, lips and
//         mouth line, chin and jaw;
//   EarLeft, EarRight  each ear: a tilted oval with a helix rim, the scapha
//         and the concha carved into it, a lobe;
//   Neck  the neck and the top of the shoulders;
//   Cap   the flat cut closing the mesh under the shoulders (not skin).
// The field is a bound on the distance (smooth unions only shorten it), close
// to the distance near the surface: what meshing and projection need.

#include <glm/glm.hpp>

namespace skg {

enum class HeadPart { Head = 0, EarLeft, EarRight, Neck, Cap };

constexpr double kHeadCutY = -0.20;

struct HeadSample {
  double distance = 0.0;
  HeadPart part = HeadPart::Head;
};

HeadSample headField(const glm::dvec3& p);
inline double headDistance(const glm::dvec3& p) { return headField(p).distance; }

// The field's gradient (central differences of step h), not normalised.
glm::dvec3 headGradient(const glm::dvec3& p, double h = 2e-4);

// Axis-aligned box holding the whole head with a margin.
void headBounds(glm::dvec3& lo, glm::dvec3& hi);

// Where named anatomical points lie on the surface (for the region points):
// forehead, nose, cheek, chin, each side given by the sign of x.
glm::dvec3 headLandmark(const char* name, double side);

}  // namespace skg
