// The multiresolution spline (a sum of per-region shares) against the
// textbook formulation written out directly (per region: Gaussian pyramids of image and mask, Laplacian,
// products with merged 3-channel masks, sums, division, collapse): the same
// pixels within float rounding, on sizes that do not halve evenly, with unused texels, with one
// region, and at explicit level counts.
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "assembly/MultiresolutionSpline.h"
#include "assembly/Regions.h"
#include "common/NormalMaps.h"

using namespace skg;

namespace {

cv::Mat textbookSpline(const std::vector<cv::Mat>& images, const cv::Mat& labels, int levels) {
  const cv::Size size = labels.size();
  if (levels <= 0) levels = splineLevels(size);
  std::vector<cv::Mat> blended(levels), weight(levels);
  for (std::size_t k = 0; k < images.size(); ++k) {
    std::vector<cv::Mat> g(levels), m(levels);
    g[0] = images[k];
    cv::Mat(labels == static_cast<int>(k)).convertTo(m[0], CV_32F, 1.0 / 255.0);
    for (int l = 1; l < levels; ++l) {
      cv::pyrDown(g[l - 1], g[l]);
      cv::pyrDown(m[l - 1], m[l]);
    }
    for (int l = 0; l < levels; ++l) {
      cv::Mat lap;
      if (l + 1 < levels) {
        cv::Mat up;
        cv::pyrUp(g[l + 1], up, g[l].size());
        lap = g[l] - up;
      } else {
        lap = g[l];
      }
      cv::Mat m3;
      cv::merge(std::vector<cv::Mat>{m[l], m[l], m[l]}, m3);
      cv::Mat contrib = lap.mul(m3);
      if (blended[l].empty()) {
        blended[l] = contrib;
        weight[l] = m3;
      } else {
        blended[l] += contrib;
        weight[l] += m3;
      }
    }
  }
  for (int l = 0; l < levels; ++l) cv::divide(blended[l], cv::max(weight[l], 1e-6), blended[l]);
  cv::Mat out = blended[levels - 1];
  for (int l = levels - 2; l >= 0; --l) {
    cv::Mat up;
    cv::pyrUp(out, up, blended[l].size());
    out = up + blended[l];
  }
  renormalize(out);
  return out;
}

cv::Mat noisyNormals(cv::Size size, int seed) {
  cv::Mat n(size, CV_32FC3);
  cv::randn(n, cv::Scalar(0, 0, 4), cv::Scalar(1, 1, 0.5));
  cv::GaussianBlur(n, n, {0, 0}, 1.0 + seed % 3);
  cv::RNG rng(seed);
  n += cv::Scalar(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), 0);
  renormalize(n);
  return n;
}

// Three regions along random curves, and a border band no region uses.
cv::Mat threeRegions(cv::Size size) {
  const cv::Mat straight = voronoiLabels({{"a", {0.2, 0.3}, 1.0}, {"b", {0.7, 0.6}, 1.0}, {"c", {0.4, 0.8}, 1.2}}, {"a", "b", "c"}, size, {});
  cv::Mat labels = curveLabels(straight, 3, size.width / 12.0, size.width / 4.0);
  labels(cv::Rect(0, 0, size.width / 9, size.height)).setTo(-1);
  cv::circle(labels, {size.width * 2 / 3, size.height / 3}, size.height / 8, cv::Scalar(-1), -1);
  return labels;
}

// The spline is computed as a sum of per-region shares: the same sums in
// another order, so within float rounding of unit vectors (1e-6).
void expectSamePixels(const cv::Mat& fast, const cv::Mat& reference) {
  ASSERT_EQ(fast.size(), reference.size());
  cv::Mat diff;
  cv::absdiff(fast, reference, diff);
  double worst = 0;
  cv::minMaxLoc(diff.reshape(1), nullptr, &worst);
  EXPECT_LE(worst, 1e-6) << "the fast spline must give the textbook spline's pixels";
}

}  // namespace

TEST(MultiresolutionSpline, GivesTheTextbookSplinesPixels) {
  for (cv::Size size : {cv::Size(512, 256), cv::Size(333, 197)}) {
    const cv::Mat labels = threeRegions(size);
    const std::vector<cv::Mat> images{noisyNormals(size, 1), noisyNormals(size, 2), noisyNormals(size, 3)};
    for (int levels : {0, 1, 3}) {
      SCOPED_TRACE(std::to_string(size.width) + "x" + std::to_string(size.height) + ", levels " + std::to_string(levels));
      expectSamePixels(multiresolutionSpline(images, labels, levels), textbookSpline(images, labels, levels));
    }
  }
}

TEST(MultiresolutionSpline, OneRegionGivesItsImageBack) {
  const cv::Size size(256, 128);
  const cv::Mat image = noisyNormals(size, 4);
  const cv::Mat labels(size, CV_32SC1, cv::Scalar(0));
  const cv::Mat out = multiresolutionSpline({image}, labels, 0);
  expectSamePixels(out, textbookSpline({image}, labels, 0));
  cv::Mat diff;
  cv::absdiff(out, image, diff);
  double worst = 0;
  cv::minMaxLoc(diff.reshape(1), nullptr, &worst);
  EXPECT_LT(worst, 1e-5) << "a pyramid collapses back to its image";
}

TEST(MultiresolutionSpline, RefusesMismatchedInputs) {
  const cv::Mat labels(64, 64, CV_32SC1, cv::Scalar(0));
  EXPECT_THROW(multiresolutionSpline({}, labels, 0), std::invalid_argument);
  EXPECT_THROW(multiresolutionSpline({cv::Mat(32, 64, CV_32FC3)}, labels, 0), std::invalid_argument);
  EXPECT_THROW(multiresolutionSpline({cv::Mat(64, 64, CV_32FC3)}, cv::Mat(64, 64, CV_8UC1), 0), std::invalid_argument);
}
