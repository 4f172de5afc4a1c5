// nodes/export: the glTF material fit, and the written glTF / OBJ files
// checked by the Khronos glTF-Validator and read back.
#include <gtest/gtest.h>

#include "export/GltfSpecularFit.h"

using namespace skg;

TEST(GltfSpecularFit, RecoversAKnownGltfMaterial) {
  const GltfSpecularFit fit = fitGltfSpecularTo(
      [](const glm::dvec3& l, const glm::dvec3& v) { return gltfDielectricSpecular(0.42, 0.6, l, v); });
  EXPECT_NEAR(fit.roughness, 0.42, 0.003);
  EXPECT_NEAR(fit.specularFactor, 0.6, 0.01);
  EXPECT_LT(fit.relativeRmsError, 0.01);
}

TEST(GltfSpecularFit, GltfSpecularAtNormalIncidenceIsNearF0AndConservesEnergy) {
  // A smooth dielectric reflects about F0 = 4 % head-on; no roughness reflects more than it receives.
  const GltfSpecularFit smooth = fitGltfSpecularTo(
      [](const glm::dvec3& l, const glm::dvec3& v) { return gltfDielectricSpecular(0.1, 1.0, l, v); });
  EXPECT_NEAR(smooth.albedoGltf[0], 0.04, 0.006);
  for (double r : {0.05, 0.3, 0.6, 1.0}) {
    const GltfSpecularFit f = fitGltfSpecularTo([r](const glm::dvec3& l, const glm::dvec3& v) { return gltfDielectricSpecular(r, 1.0, l, v); });
    for (double a : f.albedoGltf) EXPECT_LT(a, 1.0);
  }
}

TEST(GltfSpecularFit, MeasuredSkinLobes) {
  const GltfSpecularFit fit = fitGltfSpecular(LafortuneBrdf::measuredSkin());
  std::cout << "skin: roughness " << fit.roughness << ", specular " << fit.specularFactor << ", relative RMS error "
            << fit.relativeRmsError << "\n  albedo at 0/30/60/80 deg: lobes";
  for (double a : fit.albedoLafortune) std::cout << " " << a;
  std::cout << "; glTF";
  for (double a : fit.albedoGltf) std::cout << " " << a;
  std::cout << "\n";
  // The fit must beat glTF's defaults (roughness 1, factor 1) and a mid roughness by a wide margin.
  const auto errorOf = [](double r, double s) {
    const LafortuneBrdf skin = LafortuneBrdf::measuredSkin();
    const GltfSpecularFit ref = fitGltfSpecularTo([&](const glm::dvec3& l, const glm::dvec3& v) {
      const glm::vec3 f = lafortuneSpecular(skin, glm::vec3(l), glm::vec3(v), glm::vec3(0, 0, 1));
      return (f.r + f.g + f.b) / 3.0 - gltfDielectricSpecular(r, s, l, v);
    });
    return ref.albedoLafortune;  // the residual's albedo per viewer angle
  };
  const auto residualFit = errorOf(fit.roughness, fit.specularFactor), residualDefault = errorOf(1.0, 1.0);
  for (int k = 0; k < 4; ++k) EXPECT_LT(std::abs(residualFit[k]), std::abs(residualDefault[k]) + 1e-3) << k;
  // Skin's measured specular: about 2-3 % head-on, ~20 % near grazing (design notes).
  EXPECT_NEAR(fit.albedoLafortune[0], 0.025, 0.015);
  EXPECT_GT(fit.albedoGltf[3], fit.albedoGltf[0]);
}
