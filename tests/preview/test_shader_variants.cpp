// Every shader variant the renderer builds (PreviewRenderer::program: the
// features are preprocessor switches, so a variant that no other test draws
// could fail to compile only on the user's first toggle) compiles, links and
// draws finite pixels: the lights' count (1 and the most, 4), pixel or vertex
// specular, fine structure, display or linear output, the environment,
// scattering with and without the softened diffuse, specular anti-aliasing,
// and both tangent bases.
#include <gtest/gtest.h>

#include <cmath>

#include "GLTestContext.h"
#include "TestQuad.h"
#include "mesh/TangentBake.h"
#include "preview/EnvironmentLighting.h"
#include "preview/EnvironmentPresets.h"
#include "preview/PreviewRenderer.h"

using namespace skg;

TEST(Preview, EveryShaderVariantCompilesAndDrawsFinitePixels) {
  SKG_REQUIRE_GL();
  PreviewRenderer r(test::glContext()->procLoader());
  const MeshData quad = test::unitQuad();
  cv::Mat studio = studioEnvironment(32);
  normaliseEnvironment(studio);
  r.setEnvironment(prefilterEnvironment(studio, 8));
  r.setNormalMap(cv::Mat(16, 32, CV_32FC3, cv::Scalar(0.1, 0.0, 0.995)));
  r.setAlbedo(cv::Mat(4, 4, CV_32FC3, cv::Scalar(0.5, 0.4, 0.3)));
  int drawn = 0;
  for (const char* basis : {"paper", "mikktspace"}) {
    TangentFramesData frames = bakeStandardFrames(quad);
    frames.basis = basis;
    r.setMesh(quad, frames);
    for (int features = 0; features < 128; ++features) {
      PreviewSettings s;
      s.width = s.height = 8;
      s.samples = 1;
      s.camera.distance = 2.5f;
      s.lights.assign(features & 1 ? 4 : 1, PreviewLight{});
      s.specular = features & 2 ? SpecularMode::Pixel : SpecularMode::Vertex;
      s.fineStructure = features & 4;
      s.output = features & 8 ? PreviewOutput::Display : PreviewOutput::Linear;
      s.environment.enabled = features & 16;
      s.scattering = features & 32;
      s.specularAntialiasing = features & 64;
      for (const bool soften : {false, true}) {
        if (soften && !(s.scattering && s.fineStructure)) continue;  // the same program as without
        s.softenDiffuse = soften;
        cv::Mat image;
        ASSERT_NO_THROW(image = r.render(s)) << basis << " basis, features " << features << ", soften " << soften;
        ASSERT_EQ(image.size(), cv::Size(8, 8));
        EXPECT_TRUE(cv::checkRange(image)) << basis << " basis, features " << features << ", soften " << soften << ": NaN or infinite pixels";
        ++drawn;
      }
    }
  }
  EXPECT_EQ(drawn, 2 * (128 + 32));
}
