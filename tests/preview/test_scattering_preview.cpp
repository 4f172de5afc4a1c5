// Pre-integrated scattering in the GL renderer (PreviewSettings::scattering):
// off, the paper's Lambertian diffuse, unchanged; on, a small sphere lit
// from the side shows a redder, wider terminator with its total light
// within 5 % of Lambert's; softening takes the pores out of the diffuse only.
#include <gtest/gtest.h>

#include <cmath>

#include "BuiltinNodes.h"
#include "GLTestContext.h"
#include "TestQuad.h"
#include "mesh/DefaultHead.h"
#include "mesh/TangentBake.h"
#include "render/LafortuneViewNode.h"
#include "preview/PreviewRenderer.h"

using namespace skg;

namespace {

// A UV sphere of `radius` mesh units about the origin.
MeshData sphere(float radius, int segments = 96, int rings = 48) {
  MeshData m;
  for (int j = 0; j <= rings; ++j)
    for (int i = 0; i <= segments; ++i) {
      const float v = float(j) / rings, u = float(i) / segments;
      const float theta = v * 3.14159265f, phi = u * 6.2831853f;
      const glm::vec3 n(std::sin(theta) * std::sin(phi), std::cos(theta), std::sin(theta) * std::cos(phi));
      m.positions.push_back(radius * n);
      m.normals.push_back(n);
      m.uvs.emplace_back(u, 1.0f - v);
    }
  for (int j = 0; j < rings; ++j)
    for (int i = 0; i < segments; ++i) {
      const unsigned a = j * (segments + 1) + i, b = a + 1, c = a + segments + 1, d = c + 1;
      if (j > 0) m.triangles.push_back({a, c, b});
      if (j + 1 < rings) m.triangles.push_back({b, c, d});
    }
  return m;
}

// Seen from +z, lit from +x: the terminator runs down the middle of the picture.
PreviewSettings sideLit(float distance) {
  PreviewSettings s;
  s.width = s.height = 161;
  s.samples = 1;
  s.toneMap = false;
  s.exposure = 1.0f;
  s.background = glm::vec3(0);
  s.brdf = test::noLobes();
  s.fineStructure = false;
  s.camera = {0.0f, 0.0f, distance, 20.0f};
  s.lights = {PreviewLight{{1, 0, 0}, true, glm::vec3(1), 3.14159265f}};
  return s;
}

cv::Mat white() { return cv::Mat(4, 4, CV_32FC3, cv::Scalar::all(1)); }

}  // namespace

TEST(ScatteringPreview, OffIsThePapersShadingAndOnASmallSphereTheTerminatorIsRedderAndWiderWithItsEnergyKept) {
  SKG_REQUIRE_GL();
  PreviewRenderer r(test::glContext()->procLoader());
  const MeshData ball = sphere(0.004f);  // a 4 mm radius: the curvature of a nostril's wing
  r.setMesh(ball, bakeStandardFrames(ball));
  r.setAlbedo(white());
  PreviewSettings s = sideLit(0.025f);
  const cv::Mat lambert = r.render(s);
  s.scattering = true;
  const cv::Mat scattered = r.render(s);
  s.scattering = false;
  EXPECT_EQ(cv::norm(r.render(s), lambert, cv::NORM_INF), 0.0) << "off again: the paper's shading, bit for bit";

  // Along the middle row, left (unlit) of the centre.
  const int row = s.height / 2, mid = s.width / 2;
  auto px = [&](const cv::Mat& m, int x) { const cv::Vec3f v = m.at<cv::Vec3f>(row, x); return glm::vec3(v[0], v[1], v[2]); };
  int lambertReach = 0, redReach = 0;
  for (int x = mid; x >= 0; --x) {
    if (px(lambert, x).g > 0.01f) lambertReach = mid - x;
    if (px(scattered, x).r > 0.01f) redReach = mid - x;
  }
  EXPECT_GT(redReach, lambertReach + 2) << "scattered red reaches past Lambert's terminator";
  const glm::vec3 edge = px(scattered, mid - lambertReach / 2 - 1);
  EXPECT_GT(edge.r, 1.3f * edge.b) << "the terminator reddens";
  const glm::vec3 lit = px(scattered, mid + 2), flatLit = px(lambert, mid + 2);
  EXPECT_GT(lit.r, 1.1f * lit.b) << "and so does the lit side next to it";
  EXPECT_NEAR(flatLit.r, flatLit.b, 1e-4f) << "where Lambert is grey";
  EXPECT_GT(flatLit.g, 0.0f);
  const cv::Scalar a = cv::sum(lambert), b = cv::sum(scattered);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(b[c] / a[c], 1.0, 0.05) << "channel " << c << ": energy within 5 %";
}

TEST(ScatteringPreview, FlatSkinIsLambertianAndSofteningTakesThePoresOutOfTheDiffuseOnly) {
  SKG_REQUIRE_GL();
  PreviewRenderer r(test::glContext()->procLoader());
  const MeshData q = test::unitQuad();
  r.setMesh(q, bakeStandardFrames(q));
  r.setAlbedo(white());
  // Pores: a normal map of random tilts, up to 25 degrees.
  cv::Mat normals(256, 256, CV_32FC3);
  cv::RNG rng(7);
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x) {
      const float a = float(rng.uniform(0.0, 6.2831853)), t = float(rng.uniform(0.0, 0.44));
      normals.at<cv::Vec3f>(y, x) = cv::Vec3f(std::sin(t) * std::cos(a), std::sin(t) * std::sin(a), std::cos(t));
    }
  r.setNormalMap(normals);
  PreviewSettings s;
  s.width = s.height = 96;
  s.samples = 1;
  s.toneMap = false;
  s.exposure = 1.0f;
  s.brdf = test::noLobes();
  s.camera = {0.0f, 0.0f, 1.0f, 40.0f};
  s.lights = {PreviewLight{{0.3f, 0.2f, 1.0f}, true, glm::vec3(1), 3.14159265f}};
  const cv::Mat lambert = r.render(s);
  s.scattering = true;
  s.softenDiffuse = false;
  const cv::Mat sharp = r.render(s);
  EXPECT_LT(cv::norm(sharp, lambert, cv::NORM_INF), 0.02) << "a flat quad has no curvature: Lambert's diffuse";
  s.softenDiffuse = true;
  const cv::Mat soft = r.render(s);
  cv::Scalar meanSharp, devSharp, meanSoft, devSoft;
  cv::meanStdDev(sharp(cv::Rect(24, 24, 48, 48)), meanSharp, devSharp);
  cv::meanStdDev(soft(cv::Rect(24, 24, 48, 48)), meanSoft, devSoft);
  EXPECT_LT(devSoft[1], 0.6 * devSharp[1]) << "the diffuse sees the pores softened";
  EXPECT_NEAR(meanSoft[1], meanSharp[1], 0.05 * meanSharp[1]);
}

TEST(ScatteringPreview, TheDefaultHeadFromLafortuneViewsParametersReddensWhereLambertIsDark) {
  SKG_REQUIRE_GL();
  NodeRegistry registry;
  registerBuiltinNodes(registry);
  ParamSet p;
  for (const ParamSpec& spec : registry.get("LafortuneView").params) p.set(spec.name, spec.defaultValue);
  p.set("width", ParamValue(std::int64_t(200)));
  p.set("height", ParamValue(std::int64_t(200)));
  p.set("tone_map", ParamValue(false));
  p.set("samples", ParamValue(std::int64_t(1)));
  PreviewSettings s = previewSettingsFromParams(p);
  EXPECT_FALSE(s.scattering) << "off by default: the paper's shading";
  p.set("scattering", ParamValue(true));
  PreviewSettings on = previewSettingsFromParams(p);
  ASSERT_TRUE(on.scattering);
  EXPECT_EQ(on.meshUnitMm, 1000.0f);
  s.brdf = on.brdf = test::noLobes();  // the diffuse alone
  PreviewRenderer r(test::glContext()->procLoader());
  const MeshData head = makeDefaultHead();
  r.setMesh(head, bakePaperFrames(head));
  const cv::Mat lambert = r.render(s), scattered = r.render(on);
  EXPECT_GT(cv::norm(lambert, scattered, cv::NORM_L1), 0.0);
  glm::dvec3 shadowLight(0.0);
  for (int y = 0; y < lambert.rows; ++y)
    for (int x = 0; x < lambert.cols; ++x) {
      const cv::Vec3f a = lambert.at<cv::Vec3f>(y, x), b = scattered.at<cv::Vec3f>(y, x);
      if (a[1] == 0.0f && b[1] > 0.0f) shadowLight += glm::dvec3(b[0], b[1], b[2]);  // on the head, past Lambert's terminator
    }
  EXPECT_GT(shadowLight.r, 1.2 * shadowLight.b) << "the light carried into the shadows is red";
  const cv::Scalar a = cv::sum(lambert), b = cv::sum(scattered);
  EXPECT_NEAR(b[1] / a[1], 1.0, 0.05);
}
