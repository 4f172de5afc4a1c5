#pragma once
// Small glm vector helpers shared by the mesh and export code.

#include <cmath>

#include <glm/glm.hpp>

namespace skg {

// v / |v|, or `fallback` when v is shorter than minLength or not finite.
inline glm::vec3 safeNormalize(const glm::vec3& v, const glm::vec3& fallback, float minLength = 1e-20f) {
  const float len = glm::length(v);
  return len > minLength && std::isfinite(len) ? v / len : fallback;
}

// Any unit vector orthogonal to the unit vector n (for a tangent nothing else defines).
inline glm::vec3 orthogonalTo(const glm::vec3& n) {
  const glm::vec3 a = std::abs(n.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  return glm::normalize(glm::cross(n, a));
}

}  // namespace skg
