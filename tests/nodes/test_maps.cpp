// nodes/maps: height from normals against VirtualMold's ground truth and
// analytic fields.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <glm/glm.hpp>

#include "capture/VirtualMold.h"
#include "maps/HeightFromNormals.h"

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
