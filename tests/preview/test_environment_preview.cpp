// Image-based lighting in the GL renderer: analytic environments on a quad,
// the shader against EnvironmentLighting's CPU reference, the background,
// rotation, and "off" leaving every image as it was.
#include <gtest/gtest.h>

#include "GLTestContext.h"
#include "TestQuad.h"
#include "mesh/DefaultHead.h"
#include "mesh/TangentBake.h"
#include "preview/EnvironmentLighting.h"
#include "preview/EnvironmentPresets.h"
#include "preview/PreviewRenderer.h"

using namespace skg;

namespace {

MeshData quad() { return test::unitQuad(); }

// The quad facing +z, filling the centre of a 33x33 view, lit by the environment only.
PreviewSettings environmentOnly() {
  PreviewSettings s;
  s.width = s.height = 33;
  s.samples = 1;
  s.toneMap = false;
  s.exposure = 1.0f;
  s.background = glm::vec3(0);
  s.camera = {0.0f, 0.0f, 3.0f, 15.0f};
  s.lights.clear();
  s.environment.enabled = true;
  return s;
}

glm::vec3 centre(const cv::Mat& img) {
  const cv::Vec3f v = img.at<cv::Vec3f>(img.rows / 2, img.cols / 2);
  return {v[0], v[1], v[2]};
}

cv::Mat constant(float v) { return cv::Mat(64, 128, CV_32FC3, cv::Scalar::all(v)); }

}  // namespace

TEST(EnvironmentPreview, AWhiteEnvironmentLightsALambertianQuadToItsAlbedo) {
  SKG_REQUIRE_GL();
  PreviewRenderer r(test::glContext()->procLoader());
  const MeshData q = quad();
  r.setMesh(q, bakeStandardFrames(q));
  r.setEnvironment(prefilterEnvironment(constant(1.0f), 32));
  PreviewSettings s = environmentOnly();
  s.brdf = test::noLobes();
  // E = pi everywhere; radiance = albedo / pi x E = 1 (white albedo).
  EXPECT_NEAR(centre(r.render(s)).y, 1.0f, 0.01f);
  // A sky above the horizon only: E(+z) = pi / 2.
  cv::Mat sky(128, 256, CV_32FC3, cv::Scalar::all(0));
  sky.rowRange(0, 64).setTo(cv::Scalar::all(1));
  r.setEnvironment(prefilterEnvironment(sky, 32));
  EXPECT_NEAR(centre(r.render(s)).y, 0.5f, 0.02f);
}

TEST(EnvironmentPreview, SkinUnderAnEnvironmentMatchesTheCpuReference) {
  SKG_REQUIRE_GL();
  PreviewRenderer r(test::glContext()->procLoader());
  const MeshData q = quad();
  r.setMesh(q, bakeStandardFrames(q));
  cv::Mat studio = studioEnvironment(256);
  normaliseEnvironment(studio);
  const PrefilteredEnvironment env = prefilterEnvironment(studio, 32);
  r.setEnvironment(env);
  const LafortuneBrdf skin = LafortuneBrdf::measuredSkin();
  const LobeAlbedoTable table = tabulateLobeAlbedo(skin);
  for (float azimuth : {0.0f, 50.0f, 75.0f}) {
    PreviewSettings s = environmentOnly();
    s.camera = {azimuth, 0.0f, 3.0f, 6.0f};  // narrow: the centre pixel sees the quad's centre along the camera axis
    const glm::vec3 gpu = centre(r.render(s));
    const glm::vec3 toViewer(std::sin(glm::radians(azimuth)), 0.0f, std::cos(glm::radians(azimuth)));
    const glm::vec3 cpu = environmentRadiance(env, table, skin, glm::vec3(1), 1.0f, toViewer, glm::vec3(0, 0, 1));
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(gpu[c], cpu[c], 0.02f * cpu[c] + 0.002f) << "azimuth " << azimuth << " channel " << c;
  }
}

TEST(EnvironmentPreview, TheBackgroundShowsTheEnvironmentAndRotationTurnsIt) {
  SKG_REQUIRE_GL();
  PreviewRenderer r(test::glContext()->procLoader());
  const MeshData q = quad();
  r.setMesh(q, bakeStandardFrames(q));
  r.setEnvironment(prefilterEnvironment(constant(0.25f), 32));
  PreviewSettings s = environmentOnly();
  s.environment.background = true;
  s.camera.distance = 10.0f;  // the quad covers the middle third
  const cv::Mat img = r.render(s);
  EXPECT_NEAR(img.at<cv::Vec3f>(1, 1)[1], 0.25f, 0.002f);  // a corner: no quad there
  s.environment.background = false;
  EXPECT_EQ(r.render(s).at<cv::Vec3f>(1, 1)[1], 0.0f);
  s.camera.distance = 3.0f;
  // A studio environment turned by 180 degrees lights the quad differently, by 360 as before.
  cv::Mat studio = studioEnvironment(256);
  normaliseEnvironment(studio);
  r.setEnvironment(prefilterEnvironment(studio, 32));
  const glm::vec3 at0 = centre(r.render(s));
  s.environment.rotationDeg = 180.0f;
  const glm::vec3 at180 = centre(r.render(s));
  s.environment.rotationDeg = 360.0f;
  const glm::vec3 at360 = centre(r.render(s));
  EXPECT_GT(glm::length(at0 - at180), 0.05f * glm::length(at0));
  EXPECT_NEAR(glm::length(at0 - at360), 0.0f, 0.002f);
}

TEST(EnvironmentPreview, OffLeavesTheImageUnchangedAndOnlyBrdfEditsRebuildTheAlbedoTable) {
  SKG_REQUIRE_GL();
  const MeshData head = makeDefaultHead();
  const TangentFramesData frames = bakePaperFrames(head);
  PreviewSettings s;
  s.width = 160;
  s.height = 120;
  cv::Mat before, after;
  {
    PreviewRenderer r(test::glContext()->procLoader());
    r.setMesh(head, frames);
    before = r.render(s);
  }
  PreviewRenderer r(test::glContext()->procLoader());
  r.setMesh(head, frames);
  r.setEnvironment(prefilterEnvironment(constant(1.0f), 16));
  after = r.render(s);  // environment.enabled is false
  EXPECT_EQ(cv::norm(before, after, cv::NORM_INF), 0.0);
  EXPECT_EQ(r.lobeAlbedoBuilds(), 0);
  s.environment.enabled = true;
  const cv::Mat lit = r.render(s);
  EXPECT_GT(cv::mean(lit)[1], cv::mean(before)[1]);  // a white environment adds light everywhere
  EXPECT_EQ(r.lobeAlbedoBuilds(), 1);
  s.lights[0].position = glm::vec3(-1, 0.2f, 1);
  s.camera.azimuthDeg = -30.0f;
  r.render(s);
  EXPECT_EQ(r.lobeAlbedoBuilds(), 1);  // light and camera edits reuse the table
  s.brdf.lobes[2].n *= 0.5f;
  r.render(s);
  EXPECT_EQ(r.lobeAlbedoBuilds(), 2);
}
