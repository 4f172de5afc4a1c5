// The UV distortion measure (nodes/mesh/UvDistortion.h) on layouts with a
// known answer (the default head's figures: test_default_head.cpp).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>

#include "mesh/UvDistortion.h"

using namespace skg;

namespace {

// A 10 x 5 cm rectangle (in metres) with the UV of each corner given.
MeshData rectangle(const std::array<glm::vec2, 4>& uv) {
  MeshData m;
  m.positions = {{0, 0, 0}, {0.1f, 0, 0}, {0.1f, 0.05f, 0}, {0, 0.05f, 0}};
  m.normals.assign(4, glm::vec3(0, 0, 1));
  m.uvs = {uv.begin(), uv.end()};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

}  // namespace

TEST(UvDistortion, AStretchedLayoutIsAnisotropicAndASimilarOneIsNot) {
  // A square map over a 2:1 rectangle: each texel covers twice as much surface across as up.
  const auto stretched = uvDistortion(rectangle({glm::vec2(0, 0), {1, 0}, {1, 1}, {0, 1}}), cv::Size(2048, 2048));
  ASSERT_EQ(stretched.size(), 2u);
  for (const TriangleDistortion& t : stretched) {
    EXPECT_NEAR(t.anisotropy, 2.0, 1e-5);
    EXPECT_NEAR(t.texelsPerCm2, 2048.0 * 2048.0 / 50.0, 1e-3 * 2048.0 * 2048.0 / 50.0) << "the map over 50 cm^2";
  }
  EXPECT_NEAR(stretched[0].surfaceCm2 + stretched[1].surfaceCm2, 50.0, 1e-4);
  // The same UVs on a 2:1 map: anisotropy is measured in texels, which are square there.
  for (const TriangleDistortion& t : uvDistortion(rectangle({glm::vec2(0, 0), {1, 0}, {1, 1}, {0, 1}}), cv::Size(4096, 2048)))
    EXPECT_NEAR(t.anisotropy, 1.0, 1e-5);
  // Rotated by 30 degrees and scaled in UV: a similarity keeps texels square.
  const float c = std::cos(0.5236f), s = std::sin(0.5236f);
  auto similar = [&](float x, float y) { return glm::vec2(0.2f + 3.0f * (c * x - s * y), 0.1f + 3.0f * (s * x + c * y)); };
  for (const TriangleDistortion& t : uvDistortion(rectangle({similar(0, 0), similar(0.1f, 0), similar(0.1f, 0.05f), similar(0, 0.05f)}), {1024, 1024}))
    EXPECT_NEAR(t.anisotropy, 1.0, 1e-4);
  // A collapsed UV triangle is infinitely anisotropic, not a division by zero.
  const auto collapsed = uvDistortion(rectangle({glm::vec2(0, 0), {1, 0}, {2, 0}, {0, 1}}), {64, 64});
  EXPECT_TRUE(std::isinf(collapsed[0].anisotropy));
  EXPECT_TRUE(std::isfinite(collapsed[1].anisotropy));
}

TEST(UvDistortion, SummariesAreWeightedBySurfaceArea) {
  std::vector<TriangleDistortion> t(2);
  t[0] = {1.0, 100.0, 1.0, 0.1};
  t[1] = {2.0, 300.0, 3.0, 0.1};
  const DistortionSummary all = summarizeDistortion(t);
  EXPECT_EQ(all.triangles, 2);
  EXPECT_DOUBLE_EQ(all.surfaceCm2, 4.0);
  EXPECT_DOUBLE_EQ(all.anisotropyP50, 2.0) << "three quarters of the area is at 2";
  EXPECT_DOUBLE_EQ(all.densityP10, 100.0);
  const DistortionSummary first = summarizeDistortion(t, [](std::size_t i) { return i == 0; });
  EXPECT_DOUBLE_EQ(first.anisotropyP95, 1.0);
  EXPECT_EQ(first.triangles, 1);
}
