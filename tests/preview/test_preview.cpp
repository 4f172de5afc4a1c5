// The preview renderer, headless: the shader against the CPU reference of the
// Lafortune BRDF, and golden-image properties on quads and the default head.
#include <gtest/gtest.h>

#include <OpenEXR/IlmThreadPool.h>

#include "GLTestContext.h"
#include "TestQuad.h"
#include "ProcessResources.h"
#include "io/ImageFile.h"
#include "mesh/DefaultHead.h"
#include "render/RenderSession.h"
#include "mesh/MeshFile.h"
#include "support/TestPaths.h"
#include "mesh/TangentBake.h"
#include "preview/HeadlessContext.h"
#include "preview/Lafortune.h"
#include "preview/PreviewRenderer.h"

using namespace skg;

namespace {

HeadlessContext* context() { return test::glContext(); }

MeshData quad() { return test::unitQuad(); }

PreviewSettings rawSettings(int w, int h) {
  PreviewSettings s;
  s.width = w;
  s.height = h;
  s.samples = 1;
  s.toneMap = false;
  s.exposure = 1.0f;
  s.background = glm::vec3(0);
  return s;
}

// The unit quad filling the centre of a 33x33 view head-on, lit head-on by a
// white directional light: N.L = 1 and vertex lobes at the centre pixel.
PreviewSettings headOnQuad(PreviewRenderer& r, float lightIntensity) {
  const MeshData q = quad();
  r.setMesh(q, bakeStandardFrames(q));
  PreviewSettings s = rawSettings(33, 33);
  s.camera = {0.0f, 0.0f, 3.0f, 15.0f};
  s.specular = SpecularMode::Vertex;
  s.lights = {PreviewLight{glm::vec3(0, 0, 1), true, glm::vec3(1), lightIntensity}};
  return s;
}

float srgbEncode(float linear) { return linear <= 0.0031308f ? 12.92f * linear : 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f; }

glm::vec3 pixel(const cv::Mat& img, int x, int y) {
  const cv::Vec3f v = img.at<cv::Vec3f>(y, x);
  return {v[0], v[1], v[2]};
}

}  // namespace

TEST(Preview, ShaderMatchesTheCpuLafortuneWithinOnePercent) {
  SKG_REQUIRE_GL();
  PreviewRenderer r(context()->procLoader());
  // A small quad seen through a narrow field: light and view vectors are
  // formed per vertex and interpolated (the paper's scheme), so the centre
  // pixel sees the exact directions only when the vertices see nearly the same.
  MeshData q = quad();
  for (auto& p : q.positions) p *= 0.02f;
  r.setMesh(q, bakeStandardFrames(q));
  int checked = 0, lobesChecked = 0;
  for (float lightElev : {20.0f, 45.0f, 70.0f, 88.0f})
    for (float lightAz : {0.0f, 120.0f, 200.0f})
      for (float camElev : {10.0f, 40.0f, 80.0f}) {
        PreviewSettings s = rawSettings(65, 65);
        s.camera = {30.0f, camElev, 3.0f, 0.6f};
        const float le = glm::radians(lightElev), la = glm::radians(lightAz);
        // A directional light given in world space; the quad faces +z: the
        // elevation is measured from the quad's plane.
        const glm::vec3 L(std::cos(le) * std::cos(la), std::cos(le) * std::sin(la), std::sin(le));
        s.lights = {PreviewLight{L, true, glm::vec3(1), 2.0f}};
        s.specular = SpecularMode::Pixel;
        const cv::Mat img = r.render(s);
        const glm::vec3 V = glm::normalize(r.cameraPosition(s) - glm::vec3(0));
        const glm::vec3 ref = lafortuneRadiance(s.brdf, glm::vec3(1), 1.0f, glm::vec3(2.0f), L, V, glm::vec3(0, 0, 1));
        const glm::vec3 got = pixel(img, 32, 32);
        for (int c = 0; c < 3; ++c)
          EXPECT_NEAR(got[c], ref[c], 0.01 * ref[c] + 2e-4) << "light " << lightElev << "/" << lightAz << " camera " << camElev << " channel " << c;
        // The lobes alone (the shader reads them from LobeTable.h's table), where they are not negligible.
        s.diffuseScale = 0.0f;
        const glm::vec3 gotLobes = pixel(r.render(s), 32, 32);
        const glm::vec3 refLobes = lafortuneRadiance(s.brdf, glm::vec3(1), 0.0f, glm::vec3(2.0f), L, V, glm::vec3(0, 0, 1));
        for (int c = 0; c < 3; ++c)
          if (refLobes[c] > 1e-3f) {
            EXPECT_NEAR(gotLobes[c], refLobes[c], 0.01 * refLobes[c]) << "lobes, light " << lightElev << "/" << lightAz << " camera " << camElev;
            ++lobesChecked;
          }
        ++checked;
      }
  EXPECT_EQ(checked, 36);
  EXPECT_GT(lobesChecked, 50);  // 57 of the 108
}

TEST(Preview, KnownNormalMapGivesTheAnalyticNdotLImage) {
  SKG_REQUIRE_GL();
  PreviewRenderer r(context()->procLoader());
  const MeshData q = quad();
  r.setMesh(q, bakeStandardFrames(q));
  // Normals tilting left-right with u: n = normalize(0.6 sin(2 pi u), 0, 1).
  auto normalAt = [](double u) { return glm::normalize(glm::vec3(0.6f * std::sin(2 * 3.14159265 * u), 0, 1)); };
  cv::Mat map(64, 256, CV_32FC3);
  for (int y = 0; y < map.rows; ++y)
    for (int x = 0; x < map.cols; ++x) {
      const glm::vec3 n = normalAt((x + 0.5) / map.cols);
      map.at<cv::Vec3f>(y, x) = cv::Vec3f(n.x, n.y, n.z);
    }
  r.setNormalMap(map);
  PreviewSettings s = rawSettings(257, 257);
  s.camera = {0.0f, 0.0f, 3.0f, 20.0f};
  for (auto& l : s.brdf.lobes) l = {glm::vec3(0), glm::vec3(0), glm::vec3(1)};  // diffuse only
  const glm::vec3 L = glm::normalize(glm::vec3(0.5f, 0.2f, 1.0f));
  s.lights = {PreviewLight{L, true, glm::vec3(1), 3.14159265f}};
  const cv::Mat img = r.render(s);
  const glm::mat4 vp = r.viewProjection(s);
  for (float u = 0.1f; u < 0.9f; u += 0.05f) {
    const glm::vec4 clip = vp * glm::vec4(u - 0.5f, 0.0f, 0.0f, 1.0f);
    const int px = static_cast<int>((clip.x / clip.w * 0.5f + 0.5f) * s.width), py = static_cast<int>((0.5f - clip.y / clip.w * 0.5f) * s.height);
    const double expected = std::max(0.0f, glm::dot(normalAt(u), L));
    EXPECT_NEAR(pixel(img, px, py).x, expected, 0.01) << "u " << u;
  }
}

TEST(Preview, FlatNormalMapEqualsNoBumpMapping) {
  SKG_REQUIRE_GL();
  PreviewRenderer r(context()->procLoader());
  const MeshData head = makeDefaultHead();
  r.setMesh(head, bakePaperFrames(head));
  r.setNormalMap(cv::Mat(256, 512, CV_32FC3, cv::Scalar(0, 0, 1)));
  PreviewSettings s = rawSettings(200, 200);
  s.fineStructure = true;
  const cv::Mat flatMap = r.render(s);
  s.fineStructure = false;
  const cv::Mat noBump = r.render(s);
  EXPECT_LT(cv::norm(flatMap, noBump, cv::NORM_INF), 0.01 * cv::norm(noBump, cv::NORM_INF));
}

TEST(Preview, ClusterCullingSubmitsFewerTrianglesAndChangesNoPixel) {
  SKG_REQUIRE_GL();
  PreviewRenderer r(context()->procLoader());
  const MeshData head = makeDefaultHead();
  r.setMesh(head, bakePaperFrames(head));
  for (float azimuth : {0.0f, 25.0f, 110.0f, 200.0f}) {
    PreviewSettings s = rawSettings(200, 150);
    s.camera.azimuthDeg = azimuth;
    r.setClusterCulling(false);
    const cv::Mat all = r.render(s);
    EXPECT_EQ(r.trianglesSubmitted(), int(head.triangles.size()));
    r.setClusterCulling(true);
    const cv::Mat culled = r.render(s);
    EXPECT_LT(r.trianglesSubmitted(), int(0.85 * head.triangles.size())) << "azimuth " << azimuth;
    EXPECT_EQ(cv::norm(all, culled, cv::NORM_INF), 0.0) << "azimuth " << azimuth;
    EXPECT_GT(cv::norm(culled, cv::NORM_INF), 0.05) << "the head is in view";
  }
}

TEST(Preview, FineStructureChangesTheHeadAndVertexSpecularDiffersOnlyInHighlights) {
  SKG_REQUIRE_GL();
  PreviewRenderer r(context()->procLoader());
  const MeshData head = makeDefaultHead();
  r.setMesh(head, bakePaperFrames(head));
  cv::Mat bumps(512, 1024, CV_32FC3);
  cv::RNG rng(3);
  for (int y = 0; y < bumps.rows; ++y)
    for (int x = 0; x < bumps.cols; ++x) {
      const glm::vec3 n = glm::normalize(glm::vec3(0.35f * std::sin(x * 0.7f), 0.35f * std::cos(y * 0.9f), 1.0f));
      bumps.at<cv::Vec3f>(y, x) = cv::Vec3f(n.x, n.y, n.z);
    }
  r.setNormalMap(bumps);
  PreviewSettings s = rawSettings(240, 240);
  const cv::Mat with = r.render(s);
  s.fineStructure = false;
  const cv::Mat without = r.render(s);
  EXPECT_GT(cv::norm(with, without, cv::NORM_L1) / cv::norm(without, cv::NORM_L1), 0.05) << "the fine structure shows";
  // Diffuse only: the specular mode cannot matter.
  s.fineStructure = true;
  PreviewSettings diffuse = s;
  for (auto& l : diffuse.brdf.lobes) l = {glm::vec3(0), glm::vec3(0), glm::vec3(1)};
  diffuse.specular = SpecularMode::Vertex;
  const cv::Mat dv = r.render(diffuse);
  diffuse.specular = SpecularMode::Pixel;
  EXPECT_LT(cv::norm(dv, r.render(diffuse), cv::NORM_INF), 1e-3);
  // With the lobes: the modes differ, and only where there is specular light.
  const cv::Mat pixelSpec = r.render(s);
  s.specular = SpecularMode::Vertex;
  const cv::Mat vertexSpec = r.render(s);
  EXPECT_GT(cv::norm(pixelSpec, vertexSpec, cv::NORM_INF), 1e-3);
  PreviewSettings specOnly = s;
  specOnly.diffuseScale = 0;
  specOnly.specular = SpecularMode::Pixel;
  const cv::Mat sp = r.render(specOnly);
  specOnly.specular = SpecularMode::Vertex;
  const cv::Mat sv = r.render(specOnly);
  // Every difference is bounded by the specular light there (within the
  // half-float precision of the render target).
  double worst = 0;
  for (int y = 0; y < sp.rows; ++y)
    for (int x = 0; x < sp.cols; ++x)
      for (int c = 0; c < 3; ++c) {
        const double d = std::abs(pixelSpec.at<cv::Vec3f>(y, x)[c] - vertexSpec.at<cv::Vec3f>(y, x)[c]);
        const double spec = std::max(sp.at<cv::Vec3f>(y, x)[c], sv.at<cv::Vec3f>(y, x)[c]);
        worst = std::max(worst, (d - spec) / (1e-3 + 0.01 * spec));
      }
  EXPECT_LE(worst, 1.0);
}

TEST(Preview, LightAndBrdfEditsReuseTheUploadedTextures) {
  SKG_REQUIRE_GL();
  PreviewRenderer r(context()->procLoader());
  const MeshData q = quad();
  r.setMesh(q, bakeStandardFrames(q));
  r.setNormalMap(cv::Mat(8, 8, CV_32FC3, cv::Scalar(0, 0, 1)));
  const int uploads = r.uploads();
  PreviewSettings s = rawSettings(32, 32);
  r.render(s);
  EXPECT_EQ(r.lobeTableBuilds(), 1);
  s.lights[0].intensity = 3;
  s.camera.azimuthDeg = 80;
  r.render(s);
  EXPECT_EQ(r.lobeTableBuilds(), 1);  // light and camera edits reuse the pixel lobes' table
  s.brdf.lobes[2].n = glm::vec3(10);
  r.render(s);
  r.render(s);
  EXPECT_EQ(r.lobeTableBuilds(), 2);  // a BRDF edit rebuilds it, once
  EXPECT_EQ(r.uploads(), uploads);    // and none of them re-uploads the mesh or the maps
}

TEST(Preview, DisplayOutputIsSrgbEncodedWithinAnEightBitLevel) {
  SKG_REQUIRE_GL();
  PreviewRenderer r(context()->procLoader());
  PreviewSettings s = headOnQuad(r, 1.0f);
  // Radiances from deep shadow to white: the linear render against the
  // display render (an 8-bit target encoded by the shader's polynomial).
  float worst = 0.0f;
  for (float exposure : {0.002f, 0.01f, 0.05f, 0.2f, 0.6f, 1.0f, 2.0f, 2.9f}) {
    s.exposure = exposure;
    s.output = PreviewOutput::Linear;
    const float linear = std::min(1.0f, pixel(r.render(s), 16, 16).x);
    s.output = PreviewOutput::Display;
    const float display = pixel(r.render(s), 16, 16).x;
    worst = std::max(worst, std::abs(display - srgbEncode(linear)) * 255.0f);
  }
  EXPECT_LT(worst, 0.6f);  // rounding to 8 bits (0.5) plus the fit's 0.09
}

TEST(Preview, AlbedoMapIsDecodedToLinearWithinAThirdOfAPercent) {
  SKG_REQUIRE_GL();
  PreviewRenderer r(context()->procLoader());
  PreviewSettings s = headOnQuad(r, 3.14159265f);
  s.brdf.lobes = {};  // diffuse only: radiance = albedo / pi x E x N.L = albedo
  for (float albedo : {0.01f, 0.05f, 0.18f, 0.42f, 0.8f}) {
    // A uniform albedo map is stored sRGB-encoded in 8 bits: compare with the
    // value that encoding keeps, decoded exactly.
    const float encoded = std::round(srgbEncode(albedo) * 255.0f) / 255.0f;
    const float kept = std::pow((encoded + 0.055f) / 1.055f, 2.4f);
    r.setAlbedo(cv::Mat(16, 16, CV_32FC3, cv::Scalar::all(albedo)));
    const glm::vec3 got = pixel(r.render(s), 16, 16);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], kept, 0.003f * kept + 1e-5f) << "albedo " << albedo;
  }
}

TEST(Preview, EglAndOSMesaRenderAlike) {
  std::vector<cv::Mat> images;
  for (GLBackend b : {GLBackend::Egl, GLBackend::OSMesa}) {
    std::unique_ptr<HeadlessContext> ctx;
    try {
      ctx = createHeadlessContext(b);
    } catch (const std::exception& e) {
      GTEST_SKIP() << e.what();
    }
    std::printf("%s\n", ctx->description().c_str());
    PreviewRenderer r(ctx->procLoader());
    const MeshData head = makeDefaultHead();
    r.setMesh(head, bakePaperFrames(head));
    images.push_back(r.render(rawSettings(96, 96)));
  }
  if (context()) context()->makeCurrent();
  EXPECT_LT(cv::norm(images[0], images[1], cv::NORM_L1) / cv::norm(images[0], cv::NORM_L1), 0.01);
}

TEST(Preview, RealHeadWithAFlatMapMatchesNoMap) {
  SKG_REQUIRE_GL();
  SKG_REQUIRE_SHARED_DATA("heads/LeePerrySmith/LeePerrySmith.glb");
  MeshLoadOptions o;
  o.centre = true;
  o.scale = 0.025f;
  const MeshData lee = loadMeshFile(test::sharedData() / "heads/LeePerrySmith/LeePerrySmith.glb", o);
  PreviewRenderer r(context()->procLoader());
  r.setMesh(lee, bakeStandardFrames(lee));
  r.setNormalMap(cv::Mat(1024, 1024, CV_32FC3, cv::Scalar(0, 0, 1)));
  PreviewSettings s = rawSettings(160, 160);
  s.camera.distance = 0.5f;
  const cv::Mat flat = r.render(s);
  s.fineStructure = false;
  const cv::Mat none = r.render(s);
  EXPECT_GT(cv::norm(none, cv::NORM_INF), 0.05) << "the head is in view and lit";
  EXPECT_LT(cv::norm(flat, none, cv::NORM_INF), 0.01 * cv::norm(none, cv::NORM_INF));
}

// What skingraph-cook calls before it exits (nodes/ProcessResources.h): it
// must really stop the GL session and OpenEXR's workers, and leave both able
// to start again for a program that goes on.
TEST(ProcessResources, ReleaseStopsTheRenderSessionAndTheExrPoolAndBothStartAgain) {
  SKG_REQUIRE_GL();
  const MeshData q = quad();
  cv::Mat tilted(16, 16, CV_32FC3, cv::Scalar(0.3, 0.0, std::sqrt(1.0 - 0.09)));
  const RenderSession::Inputs in{std::make_shared<MeshValue>(q), std::make_shared<TangentFramesValue>(bakeStandardFrames(q)),
                                 std::make_shared<NormalMapValue>(tilted), nullptr};
  PreviewSettings s = rawSettings(33, 33);
  s.camera = {0.0f, 0.0f, 3.0f, 15.0f};
  RenderSession& session = RenderSession::instance();
  const cv::Mat before = session.render(in, s, GLBackend::Auto);
  EXPECT_GT(session.uploads(), 0);

  test::TempDir dir;
  writeImageFile(dir / "a.exr", before, {});
  readImageFile(dir / "a.exr", ColorSpace::Linear);  // SkinGraph writes EXR itself; reading goes through OpenImageIO
  EXPECT_GT(IlmThread::ThreadPool::globalThreadPool().numThreads(), 0) << "OpenImageIO's EXR reader starts OpenEXR's workers";

  releaseProcessResources();
  EXPECT_EQ(session.uploads(), 0) << "the renderer is gone";
  EXPECT_EQ(session.description(), "no context yet");
  EXPECT_EQ(IlmThread::ThreadPool::globalThreadPool().numThreads(), 0) << "OpenEXR's workers are joined";
  releaseProcessResources();  // idempotent

  const cv::Mat after = session.render(in, s, GLBackend::Auto);
  EXPECT_GT(session.uploads(), 0) << "a new context and renderer, uploaded again";
  EXPECT_EQ(cv::norm(before, after, cv::NORM_INF), 0.0) << "the same image from the new context";
  writeImageFile(dir / "b.exr", after, {});
  EXPECT_EQ(cv::norm(readImageFile(dir / "b.exr", ColorSpace::Linear), readImageFile(dir / "a.exr", ColorSpace::Linear), cv::NORM_INF),
            0.0);
  session.release();
}
