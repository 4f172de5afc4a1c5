#pragma once
// The Lafortune BRDF of skin (design notes: a 3-lobe fit of Marschner et al.
// 1999, as shipped by pbrt-v1), and its CPU reference evaluation, against
// which the shader is tested.

#include <array>

#include <glm/glm.hpp>

namespace skg {

struct LafortuneLobe {
  glm::vec3 cxy, cz, n;  // per RGB channel
  bool operator==(const LafortuneLobe&) const = default;
};

struct LafortuneBrdf {
  std::array<LafortuneLobe, 3> lobes;
  glm::vec3 rhoD;  // the measured diffuse (the renderer takes albedo from the map instead)
  static LafortuneBrdf measuredSkin();
  bool operator==(const LafortuneBrdf&) const = default;
};

// f_r(u, v) = sum_i [C_xy,i (u.v - u_z v_z) + C_z,i u_z v_z]^n_i per channel,
// with u and v unit vectors toward light and viewer in a frame whose z is the
// normal; the isotropic xy term is written without u_x, u_y so that the
// frame's tangents need not be orthogonal. A lobe whose base is <= 0 adds 0.
glm::vec3 lafortuneSpecular(const LafortuneBrdf& brdf, const glm::vec3& toLight, const glm::vec3& toViewer, const glm::vec3& normal);

// Radiance leaving the surface (before tone mapping):
// (albedo / pi * diffuseScale + specular) * E * max(N.L, 0).
glm::vec3 lafortuneRadiance(const LafortuneBrdf& brdf, const glm::vec3& albedo, float diffuseScale, const glm::vec3& irradiance,
                            const glm::vec3& toLight, const glm::vec3& toViewer, const glm::vec3& normal);

}  // namespace skg
