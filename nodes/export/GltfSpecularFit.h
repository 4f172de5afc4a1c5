#pragma once
// The glTF 2.0 material closest to a Lafortune BRDF's specular lobes, for
// tools that cannot evaluate Lafortune lobes (every glTF client).
//
// glTF's model for a dielectric (metallic = 0) is GGX with the
// height-correlated Smith visibility and Schlick's Fresnel from
// F0 = 0.04 * specularFactor to F90 = specularFactor (KHR_materials_specular,
// specularColorFactor = 1). It is linear in specularFactor, so for each
// roughness on a fine grid the factor is the closed-form weighted least
// squares solution, and the roughness with the least error wins. The error is
// measured on the cosine-weighted BRDF f * cos(theta_i) over a grid of light
// and view directions (theta 2.5..87.5 deg, phi 0..180 deg), each weighted by
// its solid angle and the view's cosine, on the mean of the lobes' three
// channels (their RGB is the measuring camera's; colour comes from the
// albedo map). docs/interop.md gives the fit for the measured skin lobes.

#include <array>
#include <functional>

#include "preview/Lafortune.h"

namespace skg {

struct GltfSpecularFit {
  float roughness = 0.5f;       // pbrMetallicRoughness.roughnessFactor (GGX alpha = roughness^2)
  float specularFactor = 1.0f;  // KHR_materials_specular.specularFactor, in [0, 1]
  double relativeRmsError = 0;  // RMS(f_gltf - f_lafortune) / RMS(f_lafortune), cosine-weighted, over the grid
  // Directional albedo (the specular energy reflected toward a viewer at
  // theta_o = 0, 30, 60, 80 deg) of the lobes and of the fitted glTF model.
  std::array<double, 4> albedoLafortune{}, albedoGltf{};  // albedoLafortune: the fitted BRDF's
};

GltfSpecularFit fitGltfSpecular(const LafortuneBrdf& brdf);
// The same fit to any BRDF (without the cosine; normal = +z), e.g. a glTF one in the tests.
GltfSpecularFit fitGltfSpecularTo(const std::function<double(const glm::dvec3& toLight, const glm::dvec3& toViewer)>& brdf);

// glTF's dielectric specular BRDF (without the cosine), for the tests and the fit.
double gltfDielectricSpecular(double roughness, double specularFactor, const glm::dvec3& toLight, const glm::dvec3& toViewer);

}  // namespace skg
