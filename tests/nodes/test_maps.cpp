// nodes/maps: height from normals against VirtualMold's ground truth and
// analytic fields.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <glm/glm.hpp>

#include "capture/VirtualMold.h"
#include "io/ImageFile.h"
#include "io/NormalEncoding.h"
#include "maps/HeightFromNormals.h"
#include "maps/ImageOps.h"
#include "maps/NormalBlend.h"
#include "support/TestPaths.h"

using namespace skg;

namespace {

// Least-squares plane a + b x + c y removed from h over the whole map.
cv::Mat withoutPlane(const cv::Mat& h) {
  cv::Mat A(static_cast<int>(h.total()), 3, CV_64F), b(static_cast<int>(h.total()), 1, CV_64F);
  for (int r = 0, i = 0; r < h.rows; ++r)
    for (int c = 0; c < h.cols; ++c, ++i) {
      A.at<double>(i, 0) = 1;
      A.at<double>(i, 1) = c;
      A.at<double>(i, 2) = r;
      b.at<double>(i) = h.at<float>(r, c);
    }
  cv::Mat coef;
  cv::solve(A, b, coef, cv::DECOMP_SVD);
  cv::Mat out(h.size(), CV_32F);
  for (int r = 0; r < h.rows; ++r)
    for (int c = 0; c < h.cols; ++c)
      out.at<float>(r, c) = static_cast<float>(h.at<float>(r, c) - coef.at<double>(0) - coef.at<double>(1) * c - coef.at<double>(2) * r);
  return out;
}

struct HeightError {
  double correlation, rmsOfRange;
};

HeightError compareHeights(const cv::Mat& truth, const cv::Mat& estimate) {
  const cv::Mat a = withoutPlane(truth), b = withoutPlane(estimate);
  cv::Scalar ma, sa, mb, sb;
  cv::meanStdDev(a, ma, sa);
  cv::meanStdDev(b, mb, sb);
  const double cov = cv::mean((a - ma[0]).mul(b - mb[0]))[0];
  double lo, hi;
  cv::minMaxLoc(a, &lo, &hi);
  cv::Mat d = a - b;
  const double rms = std::sqrt(cv::mean(d.mul(d))[0]);
  return {cov / (sa[0] * sb[0]), rms / (hi - lo)};
}

}  // namespace

TEST(HeightFromNormals, AnalyticNonTileableBumpIsRecoveredWithoutBorderRinging) {
  // A Gaussian bump and a tilt, neither periodic: FFT integration would ring at the borders.
  cv::Mat h(200, 300, CV_32F);
  for (int r = 0; r < h.rows; ++r)
    for (int c = 0; c < h.cols; ++c)
      h.at<float>(r, c) = 6.0f * std::exp(-((c - 90.0f) * (c - 90.0f) + (r - 60.0f) * (r - 60.0f)) / 800.0f) + 0.02f * c + 0.01f * r;
  const HeightMaps out = heightFromNormals(normalsFromHeight(h), {}, {1.0, 4.0});
  const HeightError e = compareHeights(h, out.heightMm);
  EXPECT_GT(e.correlation, 0.999);
  EXPECT_LT(e.rmsOfRange, 0.01);
  // The border rows are as right as the middle (no ringing).
  const cv::Mat d = withoutPlane(h) - withoutPlane(out.heightMm);
  double lo, hi;
  cv::minMaxLoc(d.row(0), &lo, &hi);
  EXPECT_LT(std::max(std::abs(lo), std::abs(hi)), 0.1);
}

TEST(HeightFromNormals, TexelSizeScalesTheHeightInMillimetres) {
  const cv::Mat h = moldHeight({SkinRegion::Cheek, 128, 1.0, 3, 0.0});
  const HeightMaps a = heightFromNormals(normalsFromHeight(h), {}, {1.0, 4.0});
  const HeightMaps b = heightFromNormals(normalsFromHeight(h), {}, {0.05, 4.0});
  EXPECT_NEAR((b.maxMm - b.minMm) / (a.maxMm - a.minMm), 0.05, 1e-4);
}

TEST(HeightFromNormals, MatchesVirtualMoldGroundTruthOnEveryRegion) {
  for (const std::string& region : skinRegionNames()) {
    MoldOptions o;
    o.region = skinRegionFromName(region);
    o.size = 512;
    o.seed = 21;
    o.curvatureDeg = 8.0;
    const cv::Mat truth = moldHeight(o);
    const HeightMaps out = heightFromNormals(normalsFromHeight(truth), {}, {1.0, 4.0});
    const HeightError e = compareHeights(truth, out.heightMm);
    std::cout << region << ": correlation " << e.correlation << ", RMS " << 100 * e.rmsOfRange << " % of the range\n";
    EXPECT_GE(e.correlation, 0.98) << region;
    EXPECT_LE(e.rmsOfRange, 0.05) << region;
  }
}

TEST(HeightFromNormals, MaskedOutTexelsAddNoTilt) {
  const cv::Mat truth = moldHeight({SkinRegion::Forehead, 256, 1.0, 5, 0.0});
  cv::Mat normals = normalsFromHeight(truth);
  cv::Mat mask(truth.size(), CV_8U, cv::Scalar(255));
  // Garbage (a steep constant tilt) in a masked-out block must not leak in.
  cv::Rect hole(40, 40, 60, 60);
  normals(hole).setTo(cv::Scalar(0.7, 0.0, 0.714));
  mask(hole).setTo(0);
  const HeightMaps out = heightFromNormals(normals, mask, {1.0, 4.0});
  cv::Mat keep = mask.clone();
  const HeightMaps reference = heightFromNormals(normalsFromHeight(truth), {}, {1.0, 4.0});
  cv::Mat d = cv::abs(withoutPlane(out.heightMm) - withoutPlane(reference.heightMm));
  const double meanOutside = cv::mean(d, keep)[0];
  double lo, hi;
  cv::minMaxLoc(withoutPlane(truth), &lo, &hi);
  EXPECT_LT(meanOutside / (hi - lo), 0.05);
  EXPECT_EQ(out.heightMm.at<float>(70, 70), 0.0f) << "outside the mask: the mean (0)";
}

TEST(HeightFromNormals, CavityIsDarkInPoresAndHalfOnFlatSkin) {
  cv::Mat h(128, 128, CV_32F, cv::Scalar(0));
  cv::circle(h, {64, 64}, 3, cv::Scalar(-2.0), cv::FILLED);
  cv::GaussianBlur(h, h, cv::Size(0, 0), 1.0);
  const HeightMaps out = heightFromNormals(normalsFromHeight(h), {}, {1.0, 4.0});
  EXPECT_LT(out.cavity.at<float>(64, 64), 0.2f);
  EXPECT_NEAR(out.cavity.at<float>(10, 10), 0.5f, 0.05f);
}

TEST(HeightFromNormals, MatchesGroundTruthFromNormalsCapturedByPhotometricStereo) {
  // The pipeline's own path: 16-bit, noisy photographs of the mold under 12
  // lights, least-squares normals, then height.
  MoldOptions o;
  o.region = SkinRegion::Cheek;
  o.size = 384;
  o.seed = 4;
  o.curvatureDeg = 8.0;
  const cv::Mat truth = moldHeight(o);
  MoldLighting lighting;
  for (int i = 0; i < 12; ++i) {
    const double az = 2 * M_PI * i / 12, el = (i % 2 ? 35.0 : 55.0) * M_PI / 180;
    lighting.directions.emplace_back(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  }
  lighting.noise = 0.002;
  lighting.bits = 16;
  const std::vector<cv::Mat> photos = photographMold(truth, normalsFromHeight(truth), lighting);
  cv::Mat L(12, 3, CV_64F);
  for (int i = 0; i < 12; ++i)
    for (int k = 0; k < 3; ++k) L.at<double>(i, k) = glm::normalize(lighting.directions[i])[k];
  const cv::Mat pinv = (L.t() * L).inv() * L.t();
  cv::Mat normals(truth.size(), CV_32FC3);
  for (int r = 0; r < truth.rows; ++r)
    for (int c = 0; c < truth.cols; ++c) {
      cv::Mat I(12, 1, CV_64F);
      for (int i = 0; i < 12; ++i) I.at<double>(i) = photos[i].at<float>(r, c);
      const cv::Mat g = pinv * I;
      const cv::Vec3f n(float(g.at<double>(0)), float(g.at<double>(1)), float(g.at<double>(2)));
      normals.at<cv::Vec3f>(r, c) = n / std::sqrt(n.dot(n));
    }
  const HeightError e = compareHeights(truth, heightFromNormals(normals, {}, {1.0, 4.0}).heightMm);
  std::cout << "captured cheek: correlation " << e.correlation << ", RMS " << 100 * e.rmsOfRange << " % of the range\n";
  EXPECT_GE(e.correlation, 0.98);
  EXPECT_LE(e.rmsOfRange, 0.05);
}

// ---------------------------------------------------------------------------
// NormalBlend and the image operations.

namespace {

cv::Mat randomNormals(cv::Size size, float tilt, int seed) {
  cv::Mat n(size, CV_32FC3);
  cv::RNG rng(seed);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const cv::Vec3f v(static_cast<float>(rng.uniform(-tilt, tilt)), static_cast<float>(rng.uniform(-tilt, tilt)), 1.0f);
      n.at<cv::Vec3f>(y, x) = v / std::sqrt(v.dot(v));
    }
  return n;
}

double maxDifference(const cv::Mat& a, const cv::Mat& b) {
  double lo, hi;
  const cv::Mat d = cv::abs(a - b);
  cv::minMaxLoc(d.reshape(1), &lo, &hi);
  return hi;
}

}  // namespace

TEST(NormalBlend, FlatBaseReturnsTheDetailAndFlatDetailTheBaseInEveryMode) {
  const cv::Size size(64, 48);
  const cv::Mat flat(size, CV_32FC3, cv::Scalar(0, 0, 1)), a = randomNormals(size, 0.8f, 1);
  for (NormalBlendMode m : {NormalBlendMode::Reoriented, NormalBlendMode::Whiteout}) {
    EXPECT_LT(maxDifference(blendNormals(flat, a, m, 1.0f), a), 1e-6) << int(m);
    EXPECT_LT(maxDifference(blendNormals(a, flat, m, 1.0f), a), 1e-6) << int(m);
  }
  // Linear averages: a flat partner halves the tilt instead (why it is only for comparison).
  EXPECT_GT(maxDifference(blendNormals(flat, a, NormalBlendMode::Linear, 1.0f), a), 0.05);
  // Strength 0: the base, whatever the detail.
  EXPECT_LT(maxDifference(blendNormals(a, randomNormals(size, 0.8f, 2), NormalBlendMode::Reoriented, 0.0f), a), 1e-6);
}

TEST(NormalBlend, ReorientedKeepsTheDetailsTiltOnASteepBase) {
  // Base tilted 45 deg about y; detail tilted 20 deg about x. RNM rotates the
  // detail with the base: the result is 20 deg from the base, as on flat skin.
  const cv::Size size(4, 4);
  const float s = std::sqrt(0.5f), d = glm::radians(20.0f);
  const cv::Mat base(size, CV_32FC3, cv::Scalar(s, 0, s)), detail(size, CV_32FC3, cv::Scalar(0, std::sin(d), std::cos(d)));
  auto angleToBase = [&](NormalBlendMode m) {
    const cv::Vec3f r = blendNormals(base, detail, m, 1.0f).at<cv::Vec3f>(0, 0);
    return glm::degrees(std::acos(std::clamp(r.dot(cv::Vec3f(s, 0, s)), -1.0f, 1.0f)));
  };
  EXPECT_NEAR(angleToBase(NormalBlendMode::Reoriented), 20.0f, 0.01f);
  // Linear averages the two directions instead: halfway between base and detail.
  EXPECT_GT(std::abs(angleToBase(NormalBlendMode::Linear) - 20.0f), 3.0f);
}

TEST(NormalBlend, StrengthScalesSlopes) {
  const cv::Mat n(2, 2, CV_32FC3, cv::Scalar(0.6, 0, 0.8));
  const cv::Vec3f twice = scaleNormalStrength(n, 2.0f).at<cv::Vec3f>(0, 0);
  EXPECT_NEAR(twice[0] / twice[2], 2 * 0.6 / 0.8, 1e-5);
  const cv::Vec3f none = scaleNormalStrength(n, 0.0f).at<cv::Vec3f>(0, 0);
  EXPECT_EQ(none, cv::Vec3f(0, 0, 1));
}

TEST(NormalBlend, GrownDetailOverLeePerrySmithsWrinkleMapKeepsBoth) {
  SKG_REQUIRE_SHARED_DATA("heads/LeePerrySmith/Infinite-Level_02_Tangent_SmoothUV.jpg");
  const cv::Mat encoded = readImageFile(test::sharedData() / "heads/LeePerrySmith/Infinite-Level_02_Tangent_SmoothUV.jpg", ColorSpace::Linear);
  const cv::Mat base = decodeNormals(encoded, NormalConvention::OpenGL);
  MoldOptions o;
  o.size = 256;
  cv::Mat tile = normalsFromHeight(moldHeight(o)), detail;
  cv::repeat(tile, base.rows / 256, base.cols / 256, detail);
  const cv::Mat out = blendNormals(base, detail, NormalBlendMode::Reoriented, 1.0f);
  // Low frequencies are the base's (the wrinkles), high ones the detail's (the pores).
  cv::Mat lowOut, lowBase;
  cv::GaussianBlur(out, lowOut, cv::Size(0, 0), 12.0);
  cv::GaussianBlur(base, lowBase, cv::Size(0, 0), 12.0);
  const double lowError = cv::norm(lowOut, lowBase, cv::NORM_L2) / std::sqrt(double(out.total()));
  cv::Mat hiOut = out - lowOut, detailLow, hiDetail;
  cv::GaussianBlur(detail, detailLow, cv::Size(0, 0), 12.0);
  hiDetail = detail - detailLow;
  std::vector<cv::Mat> a, b;
  cv::split(hiOut, a);
  cv::split(hiDetail, b);
  cv::Scalar ma, sa, mb, sb;
  cv::meanStdDev(a[0], ma, sa);
  cv::meanStdDev(b[0], mb, sb);
  const double corr = cv::mean((a[0] - ma[0]).mul(b[0] - mb[0]))[0] / (sa[0] * sb[0]);
  std::cout << "LeePerrySmith + detail: low-pass RMS from the base " << lowError << ", detail correlation " << corr << "\n";
  EXPECT_LT(lowError, 0.05);
  EXPECT_GT(corr, 0.9);
}

TEST(ImageOps, LevelsMixPackExtractResize) {
  cv::Mat img(2, 2, CV_32FC4, cv::Scalar(0.25, 0.5, 0.75, 0.3));
  const cv::Mat lv = applyLevels(img, {0.25, 0.75, 1.0, 0.0, 1.0});
  EXPECT_NEAR(lv.at<cv::Vec4f>(0, 0)[0], 0.0f, 1e-6f);
  EXPECT_NEAR(lv.at<cv::Vec4f>(0, 0)[1], 0.5f, 1e-6f);
  EXPECT_NEAR(lv.at<cv::Vec4f>(0, 0)[2], 1.0f, 1e-6f);
  EXPECT_NEAR(lv.at<cv::Vec4f>(0, 0)[3], 0.3f, 1e-6f) << "alpha untouched";
  EXPECT_NEAR(applyLevels(img, {0, 1, 2.0, 0, 1}).at<cv::Vec4f>(0, 0)[0], 0.5f, 1e-6f) << "gamma 2: 0.25^(1/2)";

  const cv::Mat a(4, 4, CV_32FC1, cv::Scalar(0)), b(2, 2, CV_32FC1, cv::Scalar(1));
  cv::Mat m(4, 4, CV_32FC1, cv::Scalar(0));
  m.col(3).setTo(1.0f);
  m.col(2).setTo(0.25f);
  const cv::Mat mix = mixByMask(a, b, m);
  EXPECT_FLOAT_EQ(mix.at<float>(1, 0), 0.0f);
  EXPECT_FLOAT_EQ(mix.at<float>(1, 2), 0.25f);
  EXPECT_FLOAT_EQ(mix.at<float>(1, 3), 1.0f);

  const cv::Mat packed = packChannels({{img, 2}, {cv::Mat(), 0}, {b, 0}}, 0.5);
  ASSERT_EQ(packed.channels(), 3);
  EXPECT_EQ(packed.size(), img.size());
  EXPECT_EQ(packed.at<cv::Vec3f>(1, 1), cv::Vec3f(0.75f, 0.5f, 1.0f));
  EXPECT_FLOAT_EQ(extractChannel(packed, 2).at<float>(0, 0), 1.0f);
  EXPECT_THROW(extractChannel(packed, 3), std::invalid_argument);

  cv::Mat ids(2, 2, CV_32FC1);
  ids.at<float>(0, 0) = 1, ids.at<float>(0, 1) = 2, ids.at<float>(1, 0) = 3, ids.at<float>(1, 1) = 4;
  const cv::Mat big = resizeImage(ids, {4, 4}, ResizeFilter::Nearest);
  EXPECT_FLOAT_EQ(big.at<float>(3, 3), 4.0f);
  EXPECT_FLOAT_EQ(resizeImage(ids, {1, 1}, ResizeFilter::Smooth).at<float>(0, 0), 2.5f) << "area average";
}
