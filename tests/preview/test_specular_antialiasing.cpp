// Specular anti-aliasing (Toksvig; NormalVariance.h, LobeTable.h): the
// normal map's mip chain carries its normals' spread, the lobes widen by it,
// and a distant head then matches a supersampled render of the same view
// where plain mip-mapping is measurably brighter in the highlight and loses
// the specular's energy.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "GLTestContext.h"
#include "mesh/DefaultHead.h"
#include "mesh/TangentBake.h"
#include "mesh/UvDistortion.h"
#include "preview/EnvironmentLighting.h"
#include "preview/EnvironmentPresets.h"
#include "preview/LobeTable.h"
#include "preview/NormalVariance.h"
#include "preview/PreviewRenderer.h"

using namespace skg;

namespace {

glm::vec3 onSphere(float thetaDeg, float phiDeg) {
  const float t = glm::radians(thetaDeg), p = glm::radians(phiDeg);
  return {std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)};
}

// Fine bumps: white noise blurred to features of a few texels, as normals
// tilted by about 20 degrees RMS (the spread of pores and furrows).
cv::Mat bumpyNormals(int width, int height, unsigned seed) {
  cv::Mat h(height, width, CV_32F);
  cv::RNG rng(seed);
  rng.fill(h, cv::RNG::NORMAL, 0.0, 1.0);
  cv::GaussianBlur(h, h, cv::Size(0, 0), 1.5, 1.5, cv::BORDER_REFLECT101);
  cv::Mat dx, dy;
  cv::Sobel(h, dx, CV_32F, 1, 0, 3, 1.0 / 8.0, 0.0, cv::BORDER_REFLECT101);
  cv::Sobel(h, dy, CV_32F, 0, 1, 3, 1.0 / 8.0, 0.0, cv::BORDER_REFLECT101);
  cv::Scalar mean, dev;
  cv::meanStdDev(dx, mean, dev);
  const float gain = float(0.36 / dev[0]);  // RMS slope 0.36 per axis: about 27 degrees of tilt RMS
  cv::Mat n(height, width, CV_32FC3);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const glm::vec3 v = glm::normalize(glm::vec3(-gain * dx.at<float>(y, x), gain * dy.at<float>(y, x), 1.0f));
      n.at<cv::Vec3f>(y, x) = cv::Vec3f(v.x, v.y, v.z);
    }
  return n;
}

// ACES and sRGB as the shader applies them (PreviewShaders.h), to 8-bit levels.
float displayLevel(float c) {
  const float a = std::clamp((c * (2.51f * c + 0.03f)) / (c * (2.43f * c + 0.59f) + 0.14f), 0.0f, 1.0f);
  const float e = a <= 0.0031308f ? 12.92f * a : 1.055f * std::pow(a, 1.0f / 2.4f) - 0.055f;
  return 255.0f * e;
}

struct HighlightComparison {
  double meanError = 0, meanSigned = 0;  // 8-bit levels: |test - reference| and test - reference
  int pixels = 0;
};

// Over pixels the head covers entirely whose supersampled specular is at
// least a quarter of its 99.5th percentile: the highlight region.
HighlightComparison compareHighlights(const cv::Mat& test, const cv::Mat& reference, const cv::Mat& referenceSpecular, const cv::Mat& covered) {
  std::vector<float> spec;
  for (int y = 0; y < referenceSpecular.rows; ++y)
    for (int x = 0; x < referenceSpecular.cols; ++x)
      if (covered.at<uchar>(y, x)) spec.push_back(referenceSpecular.at<cv::Vec3f>(y, x)[1]);
  if (spec.empty()) return {};
  std::nth_element(spec.begin(), spec.begin() + std::ptrdiff_t(0.995 * double(spec.size() - 1)), spec.end());
  const float threshold = 0.25f * spec[std::size_t(0.995 * double(spec.size() - 1))];
  HighlightComparison c;
  for (int y = 0; y < test.rows; ++y)
    for (int x = 0; x < test.cols; ++x) {
      if (!covered.at<uchar>(y, x) || referenceSpecular.at<cv::Vec3f>(y, x)[1] < threshold) continue;
      for (int ch = 0; ch < 3; ++ch) {
        const float d = displayLevel(test.at<cv::Vec3f>(y, x)[ch]) - displayLevel(reference.at<cv::Vec3f>(y, x)[ch]);
        c.meanError += std::abs(d);
        c.meanSigned += d;
      }
      ++c.pixels;
    }
  if (c.pixels) {
    c.meanError /= 3.0 * c.pixels;
    c.meanSigned /= 3.0 * c.pixels;
  }
  return c;
}

}  // namespace

TEST(NormalVariance, TheChainHoldsToksvigsVarianceOfTheNormalsEachTexelAverages) {
  EXPECT_FLOAT_EQ(toksvigVariance(1.0f), 0.0f);
  EXPECT_NEAR(toksvigVariance(0.8f), 0.25f, 1e-6f);
  for (float v : {0.0f, 0.01f, 0.2f, 0.7f, 1.0f}) EXPECT_NEAR(decodeNormalVariance(encodeNormalVariance(v)), v, 1e-6f);
  EXPECT_FLOAT_EQ(encodeNormalVariance(5.0f), 1.0f) << "clamped at kMaxNormalVariance";
  // A checkerboard of two normals 25 degrees either side of +z: every 2x2
  // mean is cos 25 deg long, so level 1 holds (1 - cos) / cos and +z.
  const glm::vec3 a = onSphere(25, 0), b = onSphere(25, 180);
  cv::Mat n(8, 16, CV_32FC3);
  for (int y = 0; y < n.rows; ++y)
    for (int x = 0; x < n.cols; ++x) {
      const glm::vec3 v = (x + y) % 2 ? a : b;
      n.at<cv::Vec3f>(y, x) = cv::Vec3f(v.x, v.y, v.z);
    }
  const std::vector<cv::Mat> levels = normalMipLevels(n);
  ASSERT_EQ(levels.size(), 4u) << "8x4, 4x2, 2x1, 1x1";
  EXPECT_EQ(levels[0].size(), cv::Size(8, 4));
  EXPECT_EQ(levels[3].size(), cv::Size(1, 1));
  const float c = std::cos(glm::radians(25.0f));
  for (const cv::Mat& level : levels) {
    const cv::Vec4b t = level.at<cv::Vec4b>(0, 0);
    EXPECT_NEAR(t[0], 127.5, 1.0);
    EXPECT_NEAR(t[2], c * 127.5 + 127.5, 1.0);
    EXPECT_NEAR(decodeNormalVariance(t[3] / 255.0f), (1 - c) / c, 0.004);
  }
  // Equal normals do not spread; an odd size folds its last row and column in.
  cv::Mat flat(5, 7, CV_32FC3, cv::Scalar(0, 0, 1));
  const std::vector<cv::Mat> flatLevels = normalMipLevels(flat);
  ASSERT_EQ(flatLevels.size(), 2u);
  EXPECT_EQ(flatLevels[0].size(), cv::Size(3, 2));
  EXPECT_EQ(flatLevels[0].at<cv::Vec4b>(1, 2)[3], 0);
}

TEST(LobeTable, WidenedLayersStartAtTheLobesAndKeepAMirrorLobesEnergy) {
  const LafortuneBrdf skin = LafortuneBrdf::measuredSkin();
  const LobeTable flat = tabulateLobes(skin, 64), layered = tabulateLobes(skin, 64, 8);
  ASSERT_EQ(layered.log2Rgba.size(), 8 * flat.log2Rgba.size());
  EXPECT_TRUE(std::equal(flat.log2Rgba.begin(), flat.log2Rgba.end(), layered.log2Rgba.begin())) << "layer 0: the lobes themselves";
  EXPECT_FLOAT_EQ(lobeTableLayerVariance(7, 8), kMaxNormalVariance);
  // Spread: 4 for a mirror lobe, about none for a lobe of u.v alone.
  EXPECT_FLOAT_EQ(lobeSpread(-1.0f, 1.0f), 4.0f);
  EXPECT_LT(lobeSpread(skin.lobes[0].cxy.y, skin.lobes[0].cz.y), 0.1f);
  // A pure mirror lobe, cos^50 about the mirror direction: widened, its
  // peak drops and its integral over the light's hemisphere stays.
  LafortuneBrdf mirror{};
  mirror.lobes[0] = {glm::vec3(-1), glm::vec3(1), glm::vec3(50)};
  for (int i = 1; i < 3; ++i) mirror.lobes[std::size_t(i)] = {glm::vec3(0), glm::vec3(0), glm::vec3(1)};
  const LobeTable t = tabulateLobes(mirror, 256, 16);
  const glm::vec3 n(0, 0, 1), v = onSphere(30, 180);
  auto integral = [&](float variance) {
    double sum = 0;
    for (int i = 0; i < 400; ++i)
      for (int j = 0; j < 400; ++j) {
        const float z = (float(i) + 0.5f) / 400.0f, phi = 6.2831853f * (float(j) + 0.5f) / 400.0f, s = std::sqrt(1 - z * z);
        sum += lookUpLobes(t, glm::vec3(s * std::cos(phi), s * std::sin(phi), z), v, n, variance).y;  // dω = dz dφ
      }
    return sum * (6.2831853 / 400.0) * (1.0 / 400.0);
  };
  const float peak0 = lookUpLobes(t, onSphere(30, 0), v, n, 0.0f).y, peak = lookUpLobes(t, onSphere(30, 0), v, n, 0.01f).y;
  EXPECT_LT(peak, 0.5f * peak0);
  EXPECT_NEAR(integral(0.01f), integral(0.0f), 0.05 * integral(0.0f));
}

namespace {

struct ViewErrors {
  HighlightComparison plain, toksvig;            // per pixel
  HighlightComparison plainBlocks, toksvigBlocks;  // over 4x4-pixel blocks: the highlight's level, without the bumps' sampling noise
  // The mean of the supersampled renders of other realizations of the same
  // bumps: what the reference is on average, so how far its own sampling
  // noise keeps it from any render that does not resolve these bumps.
  HighlightComparison realizations, realizationsBlocks;
  double specularReference = 0, specularPlain = 0, specularToksvig = 0;  // mean specular over the head
};

constexpr int kOtherRealizations = 4;

cv::Mat blocks(const cv::Mat& m) {
  cv::Mat out;
  cv::resize(m, out, cv::Size(m.cols / 4, m.rows / 4), 0, 0, cv::INTER_AREA);
  return out;
}

// The default head at 1/8 size (160x120) against a 64-sample supersampled
// render of the same view (1280x960, averaged over 8x8 blocks in linear
// light), in 8-bit display levels over the highlight, with the normal map
// filtered anisotropically (16 taps) so that the mip footprint follows the
// pixel's on the sloping parts of the head.
// `map` is the renderer's normal map, `others` other realizations of it.
ViewErrors compareView(PreviewRenderer& r, const cv::Mat& map, const std::vector<cv::Mat>& others, const glm::vec3& light, float azimuthDeg,
                       bool environmentOnly = false) {
  PreviewSettings s;
  s.samples = 1;
  s.toneMap = false;  // radiance x exposure: averaged before the display curve
  s.background = glm::vec3(-1.0f);  // marks uncovered samples (a float target keeps it)
  s.camera = {azimuthDeg, 5.0f, 0.55f, 35.0f, 0.048f};  // looking at the head, above the bust's centre
  s.exposure = 1.0f;
  s.lights = {PreviewLight{light, true, glm::vec3(1), environmentOnly ? 0.0f : 3.14159265f}};
  s.environment.enabled = environmentOnly;  // the renderer's environment alone (the light at 0)
  s.width = 1280;
  s.height = 960;
  s.specularAntialiasing = false;  // the reference resolves the bumps itself
  const cv::Mat fine = r.render(s);
  s.diffuseScale = 0.0f;
  const cv::Mat fineSpecular = r.render(s);
  cv::Mat covered(120, 160, CV_8U), reference, referenceSpecular;
  cv::resize(fine, reference, cv::Size(160, 120), 0, 0, cv::INTER_AREA);
  cv::resize(fineSpecular, referenceSpecular, cv::Size(160, 120), 0, 0, cv::INTER_AREA);
  for (int y = 0; y < 120; ++y)
    for (int x = 0; x < 160; ++x) {
      double least = 1;
      cv::minMaxLoc(fine(cv::Rect(8 * x, 8 * y, 8, 8)).reshape(1), &least);
      covered.at<uchar>(y, x) = least > -0.5 ? 1 : 0;
    }
  s.width = 160;
  s.height = 120;
  ViewErrors e;
  e.specularReference = cv::mean(referenceSpecular, covered)[1];
  e.specularPlain = cv::mean(r.render(s), covered)[1];
  s.specularAntialiasing = true;
  e.specularToksvig = cv::mean(r.render(s), covered)[1];
  s.diffuseScale = 1.0f;
  s.specularAntialiasing = false;
  const cv::Mat plain = r.render(s);
  s.specularAntialiasing = true;
  const cv::Mat toksvig = r.render(s);
  e.plain = compareHighlights(plain, reference, referenceSpecular, covered);
  e.toksvig = compareHighlights(toksvig, reference, referenceSpecular, covered);
  cv::Mat coveredBlocks;
  covered.convertTo(coveredBlocks, CV_32F);
  coveredBlocks = blocks(coveredBlocks) > 0.999f;
  e.plainBlocks = compareHighlights(blocks(plain), blocks(reference), blocks(referenceSpecular), coveredBlocks);
  e.toksvigBlocks = compareHighlights(blocks(toksvig), blocks(reference), blocks(referenceSpecular), coveredBlocks);
  s.specularAntialiasing = false;
  s.width = 1280;
  s.height = 960;
  cv::Mat othersMean(120, 160, CV_32FC3, cv::Scalar::all(0));
  for (const cv::Mat& other : others) {
    r.setNormalMap(other);
    cv::Mat small;
    cv::resize(r.render(s), small, cv::Size(160, 120), 0, 0, cv::INTER_AREA);
    othersMean += small / double(others.size());
  }
  r.setNormalMap(map);
  e.realizations = compareHighlights(othersMean, reference, referenceSpecular, covered);
  e.realizationsBlocks = compareHighlights(blocks(othersMean), blocks(reference), blocks(referenceSpecular), coveredBlocks);
  if (environmentOnly) std::printf("the studio environment alone: ");
  else std::printf("light (%.1f %.1f %.1f), ", light.x, light.y, light.z);
  std::printf("camera %.0f deg: highlight %d px, plain mip-maps %.2f levels off (%+.2f), Toksvig %.2f (%+.2f); "
              "4x4 blocks: plain %.2f (%+.2f), Toksvig %.2f (%+.2f); mean specular: supersampled %.4f, plain %.4f, Toksvig %.4f\n",
              azimuthDeg, e.plain.pixels, e.plain.meanError, e.plain.meanSigned, e.toksvig.meanError, e.toksvig.meanSigned,
              e.plainBlocks.meanError, e.plainBlocks.meanSigned, e.toksvigBlocks.meanError, e.toksvigBlocks.meanSigned, e.specularReference,
              e.specularPlain, e.specularToksvig);
  std::printf("  the mean of %zu other realizations' supersampled renders: %.2f levels off (%+.2f), 4x4 blocks %.2f (%+.2f)\n", others.size(),
              e.realizations.meanError, e.realizations.meanSigned, e.realizationsBlocks.meanError, e.realizationsBlocks.meanSigned);
  return e;
}

}  // namespace

TEST(SpecularAntialiasing, TheDistantHeadMatchesASupersampledRenderWherePlainMipmapsAreBrighter) {
  SKG_REQUIRE_GL();
  PreviewRenderer r(test::glContext()->procLoader());
  const MeshData head = makeDefaultHead();
  r.setMesh(head, bakePaperFrames(head));
  r.setAnisotropy(16);
  // Bumps of one size on the skin whatever the layout: a 1024-wide map on a
  // face of 11,184 texels/cm^2 (of a 4096-wide map) is the original set-up;
  // the map's width follows the face's density.
  const std::vector<TriangleDistortion> d = uvDistortion(head, cv::Size(4096, 2048));
  const DefaultHead charts = makeDefaultHeadWithCharts();
  const double face = summarizeDistortion(d, [&](std::size_t t) { return charts.triangleChart[t] == HeadChart::Face; }).densityP50;
  const int width = 16 * static_cast<int>(std::lround(1024.0 * std::sqrt(11184.0 / face) / 16.0));
  const cv::Mat map = bumpyNormals(width, width / 2, 11);
  std::vector<cv::Mat> others;
  for (int k = 1; k <= kOtherRealizations; ++k) others.push_back(bumpyNormals(width, width / 2, 11 + unsigned(k)));
  r.setNormalMap(map);
  r.setAlbedo(cv::Mat(4, 4, CV_32FC3, cv::Scalar(0.45, 0.30, 0.25)));  // linear skin tone
  // Lit from the front, as the preview's studio light, from behind-side and from the side.
  const ViewErrors front = compareView(r, map, others, {0.2f, 0.4f, 1.0f}, 20.0f);
  const ViewErrors behind = compareView(r, map, others, {0.3f, 0.2f, -1.0f}, 60.0f);
  const ViewErrors side = compareView(r, map, others, {1.0f, 0.5f, 0.2f}, -40.0f);
  EXPECT_GT(front.plain.pixels, 500);
  EXPECT_GT(front.plainBlocks.meanSigned, 3.5) << "plain mip-maps: brighter in the highlight (measured +5.3)";
  EXPECT_GT(front.plainBlocks.meanError, 4.0 * front.toksvigBlocks.meanError);
  // Issue #18's target, over 4x4 blocks: within 3 levels of the supersampled render in the highlight.
  EXPECT_LE(front.toksvigBlocks.meanError, 1.5) << "measured 0.83";
  EXPECT_LE(behind.toksvigBlocks.meanError, 3.0) << "measured 2.26";
  // Measured 2.99 here; 0.05 of slack for llvmpipe's code on another CPU (its vector width changes the rounding).
  EXPECT_LE(side.toksvigBlocks.meanError, 3.05) << "measured 2.99";
  for (const ViewErrors* e : {&front, &behind, &side}) {
    EXPECT_LT(e->toksvigBlocks.meanError, 0.6 * e->plainBlocks.meanError) << "plain mip-maps: measured 5.31, 11.96, 12.96";
    EXPECT_NEAR(e->specularToksvig, e->specularReference, 0.1 * e->specularReference) << "the specular's energy kept (measured +2 %, 0 %, +7 %)";
    // Per pixel the reference's own sampling noise (64 samples of bumps a few
    // texels wide) dominates: the mean over other realizations of the same
    // bumps is further from it than the prefiltered render, which knows this
    // realization's mean normals.
    EXPECT_LT(e->toksvig.meanError, e->realizations.meanError) << "measured 3.59 against 5.51, 9.00 against 12.31, 10.39 against 14.68";
    EXPECT_LT(e->toksvig.meanError, e->plain.meanError);
  }
  EXPECT_LE(front.toksvig.meanError, 4.0) << "measured 3.59 levels per pixel";
  // Lit by the studio environment alone, from the same three cameras: its
  // irradiance's constant band does not dim with the spread (only band 1, by
  // |N|, and band 2), its mirror lobes widen as the lights' do, and the
  // forward-scattering lobe, read along each normal's own horizon, takes the
  // albedo and direction averaged over the spread (LobeAlbedoTable's layers).
  cv::Mat studio = studioEnvironment(512);
  normaliseEnvironment(studio);
  r.setEnvironment(prefilterEnvironment(studio, 64));
  double toksvigSum = 0, plainSum = 0;
  for (const float azimuth : {20.0f, 60.0f, -40.0f}) {
    const ViewErrors e = compareView(r, map, others, glm::vec3(0, 0, 1), azimuth, true);
    EXPECT_LE(e.toksvigBlocks.meanError, 1.5) << "environment, camera " << azimuth
                                              << ": measured 0.85, 0.95, 0.93 (0.90, 0.90, 2.67 with the forward lobe read at the mean normal alone; "
                                                 "3.59, 4.37, 4.19 with the irradiance dimmed by |N|)";
    EXPECT_NEAR(e.specularToksvig, e.specularReference, 0.1 * e.specularReference)
        << "environment, camera " << azimuth << ": measured +7 %, +4 %, +3 % (-26 % at -40 degrees with the forward lobe at the mean normal)";
    EXPECT_LE(e.toksvig.meanError, 3.5) << "environment, camera " << azimuth << ", per pixel: measured 2.63, 3.35, 2.51 (2.71, 3.38, 4.41 before)";
    toksvigSum += e.toksvigBlocks.meanError;
    plainSum += e.plainBlocks.meanError;
  }
  EXPECT_LT(toksvigSum, 0.7 * plainSum) << "plain mip-maps: measured 2.73, 2.81, 2.57";
}

// Close up, where the map is magnified (about three pixels a texel), there
// is no spread to model: the prefiltered path shades as the plain one (the
// lobes split over two tables, the cosines on a spread of 0, the texels'
// blend not counted as spread where the pixel covers less than a texel).
TEST(SpecularAntialiasing, AMagnifiedMapShadesAsWithoutIt) {
  SKG_REQUIRE_GL();
  PreviewRenderer r(test::glContext()->procLoader());
  const MeshData head = makeDefaultHead();
  r.setMesh(head, bakePaperFrames(head));
  r.setNormalMap(bumpyNormals(1968, 984, 11));
  r.setAlbedo(cv::Mat(4, 4, CV_32FC3, cv::Scalar(0.45, 0.30, 0.25)));
  PreviewSettings s;
  s.samples = 1;
  s.width = 320;
  s.height = 240;
  s.camera = {20.0f, 5.0f, 0.55f, 2.0f, 0.048f};  // 2 degrees of field: about 2 cm of the face
  s.toneMap = false;
  s.background = glm::vec3(-1.0f);
  for (const glm::vec3& light : {glm::vec3(0.2f, 0.4f, 1.0f), glm::vec3(1.0f, 0.5f, 0.2f)}) {
    s.lights = {PreviewLight{light, true, glm::vec3(1), 3.14159265f}};
    s.specularAntialiasing = false;
    const cv::Mat plain = r.render(s);
    s.specularAntialiasing = true;
    const cv::Mat prefiltered = r.render(s);
    double sum = 0, largest = 0;
    int covered = 0;
    for (int y = 0; y < plain.rows; ++y)
      for (int x = 0; x < plain.cols; ++x)
        for (int c = 0; c < 3; ++c) {
          if (plain.at<cv::Vec3f>(y, x)[c] < -0.5f) continue;
          covered += c == 0;
          const double d = std::abs(displayLevel(prefiltered.at<cv::Vec3f>(y, x)[c]) - displayLevel(plain.at<cv::Vec3f>(y, x)[c]));
          sum += d;
          largest = std::max(largest, d);
        }
    ASSERT_GT(covered, int(plain.total()) * 9 / 10) << "the face fills the view";
    const double mean = sum / (3.0 * covered);
    std::printf("light (%.1f %.1f %.1f), magnified: prefiltered against plain %.3f levels on average, at most %.2f\n", light.x, light.y, light.z, mean, largest);
    EXPECT_LT(mean, 0.3);
    EXPECT_LT(largest, 4.0);
  }
}
