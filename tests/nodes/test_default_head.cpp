// DefaultHead: a plausible head mesh, a face-centric UV layout at nearly
// uniform texel density, and a skin-tone albedo with alpha on the islands.
#include <algorithm>

#include <gtest/gtest.h>

#include "mesh/DefaultHead.h"
#include "mesh/TangentBake.h"

using namespace skg;

namespace {

double uvArea(const MeshData& m, const glm::uvec3& t) {
  const glm::vec2 a = m.uvs[t.y] - m.uvs[t.x], b = m.uvs[t.z] - m.uvs[t.x];
  return 0.5 * std::abs(double(a.x) * b.y - double(a.y) * b.x);
}
double area3(const MeshData& m, const glm::uvec3& t) {
  return 0.5 * glm::length(glm::cross(m.positions[t.y] - m.positions[t.x], m.positions[t.z] - m.positions[t.x]));
}

}  // namespace

TEST(DefaultHead, SizeProportionsAndOrientation) {
  const MeshData m = makeDefaultHead();
  EXPECT_GE(m.positions.size(), 8000u);
  EXPECT_LE(m.positions.size(), 15000u);
  glm::vec3 lo(1e9f), hi(-1e9f);
  for (const auto& p : m.positions) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  const glm::vec3 size = hi - lo;
  // A head (with ears and nose) and neck: ~17 cm wide, ~21 cm deep, taller than both.
  EXPECT_NEAR(size.x, 0.17, 0.03);
  EXPECT_NEAR(size.z, 0.22, 0.04);
  EXPECT_GT(size.y, size.z);
  // The nose is the front-most point, on the mid-line, below the eyes.
  const auto front = std::max_element(m.positions.begin(), m.positions.end(), [](auto& a, auto& b) { return a.z < b.z; });
  EXPECT_NEAR(front->x, 0.0f, 0.01f);
  EXPECT_LT(front->y, 0.0f);
  EXPECT_GT(front->y, -0.05f);
  // Smooth, outward shading: unit normals agreeing with every triangle's face normal.
  for (const auto& n : m.normals) ASSERT_NEAR(glm::length(n), 1.0f, 1e-4f);
  int disagree = 0;
  for (const auto& t : m.triangles) {
    const glm::vec3 fn = glm::cross(m.positions[t.y] - m.positions[t.x], m.positions[t.z] - m.positions[t.x]);
    if (glm::dot(fn, m.normals[t.x] + m.normals[t.y] + m.normals[t.z]) <= 0) ++disagree;
  }
  EXPECT_EQ(disagree, 0);
}

TEST(DefaultHead, FaceTakesMostOfTheTextureAtNearlyUniformDensity) {
  const MeshData m = makeDefaultHead();
  double faceUv = 0, totalUv = 0;
  std::vector<double> density;  // texels of a 4096 x 2048 map per cm^2 of face
  for (const auto& t : m.triangles) {
    const double a = uvArea(m, t);
    totalUv += a;
    double phi, eps;
    const glm::vec2 c = (m.uvs[t.x] + m.uvs[t.y] + m.uvs[t.z]) / 3.0f;
    if (c.x > 0.86f) continue;
    headDirectionAt(c.x, c.y, phi, eps);
    if (std::abs(phi) > 70 || eps < -50 || eps > 55) continue;
    faceUv += a;
    density.push_back(a * 4096.0 * 2048.0 / (area3(m, t) * 1e4));
  }
  EXPECT_GT(faceUv, 0.5) << "the face takes over half of the texture";
  EXPECT_LE(totalUv, 1.0 + 1e-6) << "islands do not overlap";
  std::sort(density.begin(), density.end());
  const double p10 = density[density.size() / 10], p50 = density[density.size() / 2], p90 = density[density.size() * 9 / 10];
  std::printf("face texel density (4096x2048): p10 %.0f, median %.0f, p90 %.0f texels/cm^2\n", p10, p50, p90);
  EXPECT_GT(p10, 0.6 * p50);
  EXPECT_LT(p90, 1.5 * p50);
  for (const auto& uv : m.uvs) ASSERT_TRUE(uv.x >= 0 && uv.x <= 1 && uv.y >= 0 && uv.y <= 1);
}

TEST(DefaultHead, FramesBakeCleanlyAcrossTheIslandSeam) {
  const MeshData m = makeDefaultHead();
  for (const TangentFramesData& f : {bakePaperFrames(m), bakeStandardFrames(m)})
    for (std::size_t i = 0; i < f.dU.size(); ++i) {
      ASSERT_NEAR(glm::length(f.dU[i]), 1.0f, 1e-3f) << f.basis << " " << i;
      ASSERT_EQ(f.handedness[i], 1.0f) << f.basis << ": the layout mirrors nothing";
    }
}

TEST(DefaultHead, AlbedoIsSkinWithRedderCheeksAndAlphaOnTheIslands) {
  const cv::Mat a = makeHeadAlbedo(1024, 512, 1);
  ASSERT_EQ(a.type(), CV_32FC4);
  auto at = [&](double phi, double eps) {
    // Face island forward map, as DefaultHead.h describes it.
    double e = eps, v = e < -55 ? 0.03 * (e + 90) / 35 : e <= 60 ? 0.03 + 0.94 * (e + 55) / 115 : 0.97 + 0.03 * (e - 60) / 30;
    const double w = 0.5 + 0.5 * std::cos(std::clamp(eps, -70.0, 70.0) * CV_PI / 180);
    const double u = 0.5 + 0.35 * (phi / 75.0) * w;
    return a.at<cv::Vec4f>(static_cast<int>((1 - v) * 512), static_cast<int>(u * 1024));
  };
  const cv::Vec4f cheek = at(30, -8), forehead = at(0, 28), corner = a.at<cv::Vec4f>(2, 2);
  EXPECT_GT(cheek[0] / cheek[1], forehead[0] / forehead[1]) << "cheeks redder than the forehead";
  EXPECT_GT(forehead[0] + forehead[1] + forehead[2], cheek[0] + cheek[1] + cheek[2]) << "forehead lighter";
  EXPECT_GT(cheek[0], cheek[1]);
  EXPECT_GT(cheek[1], cheek[2]) << "skin: R > G > B";
  EXPECT_EQ(cheek[3], 1.0f);
  EXPECT_EQ(corner[3], 0.0f) << "the face island's corners are outside the layout";
  double phi, eps;
  double islands = 0;
  for (int y = 0; y < 512; y += 4)
    for (int x = 0; x < 1024; x += 4) islands += headDirectionAt((x + 0.5) / 1024, 1 - (y + 0.5) / 512, phi, eps);
  EXPECT_NEAR(cv::mean(a)[3], islands / (128 * 256), 0.01);
}
