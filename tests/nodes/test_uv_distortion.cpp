// The UV distortion measure (nodes/mesh/UvDistortion.h) on layouts with a
// known answer, and the default head's figures.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>

#include "mesh/DefaultHead.h"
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
  // The unit square on a 2:1 rectangle: each texel covers twice as much surface across as up.
  const auto stretched = uvDistortion(rectangle({glm::vec2(0, 0), {1, 0}, {1, 1}, {0, 1}}), cv::Size(4096, 2048));
  ASSERT_EQ(stretched.size(), 2u);
  for (const TriangleDistortion& t : stretched) {
    EXPECT_NEAR(t.anisotropy, 2.0, 1e-5);
    EXPECT_NEAR(t.texelsPerCm2, 4096.0 * 2048.0 / 50.0, 1e-3 * 4096.0 * 2048.0 / 50.0) << "the map over 50 cm^2";
  }
  EXPECT_NEAR(stretched[0].surfaceCm2 + stretched[1].surfaceCm2, 50.0, 1e-4);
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

TEST(UvDistortion, TheDefaultHeadsFaceIslandAgainstTheWholeSkin) {
  // The figures issue #18 sets targets for (docs/heads.md): the face island
  // (u in [0.15, 0.85]) and the whole mesh, on the 4096 x 2048 face map.
  const MeshData head = makeDefaultHead();
  const std::vector<TriangleDistortion> d = uvDistortion(head, cv::Size(4096, 2048));
  auto faceIsland = [&](std::size_t i) {
    const glm::uvec3& t = head.triangles[i];
    const float u = (head.uvs[t.x].x + head.uvs[t.y].x + head.uvs[t.z].x) / 3.0f;
    return u >= 0.15f && u <= 0.85f;
  };
  const DistortionSummary face = summarizeDistortion(d, faceIsland), whole = summarizeDistortion(d);
  std::printf("face island: %.0f cm^2, anisotropy p50 %.2f p95 %.2f, texels/cm^2 p10 %.0f p50 %.0f p90 %.0f\n", face.surfaceCm2, face.anisotropyP50,
              face.anisotropyP95, face.densityP10, face.densityP50, face.densityP90);
  std::printf("whole skin:  %.0f cm^2, anisotropy p50 %.2f p95 %.2f, texels/cm^2 p10 %.0f p50 %.0f p90 %.0f\n", whole.surfaceCm2, whole.anisotropyP50,
              whole.anisotropyP95, whole.densityP10, whole.densityP50, whole.densityP90);
  EXPECT_GT(face.surfaceCm2, 0.2 * whole.surfaceCm2);
  EXPECT_LE(whole.uvArea, 1.0 + 1e-6) << "islands do not overlap";
  // Today's layout (before issue #18's rework): texels nearly square on the
  // face, stretched behind it, and a face far denser than the rest.
  EXPECT_LT(face.anisotropyP50, 2.0);
  EXPECT_GT(whole.anisotropyP95, face.anisotropyP95);
  EXPECT_GT(face.densityP50, whole.densityP10);
}
