#include "NormalVariance.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace skg {

// Logarithmic above the knee: adjacent 8-bit codes (and adjacent layers of
// LobeTable.h's table) differ by a constant ratio of 1 + s2 / knee, so the
// lobes' exponents n / (1 + spread n s2) step by a bounded ratio everywhere.
float encodeNormalVariance(float variance) {
  const float v = std::clamp(variance, 0.0f, kMaxNormalVariance);
  return std::log1p(v / kNormalVarianceKnee) / std::log1p(kMaxNormalVariance / kNormalVarianceKnee);
}

float decodeNormalVariance(float encoded) {
  const float e = std::clamp(encoded, 0.0f, 1.0f);
  return kNormalVarianceKnee * std::expm1(e * std::log1p(kMaxNormalVariance / kNormalVarianceKnee));
}

namespace {

// One level down: each texel the mean of the 2x2 (at an odd edge, 2x3, 3x2 or 3x3) block above it.
cv::Mat halve(const cv::Mat& means) {
  const int w = std::max(1, means.cols / 2), h = std::max(1, means.rows / 2);
  cv::Mat out(h, w, CV_32FC3);
  for (int y = 0; y < h; ++y) {
    const int y0 = std::min(2 * y, means.rows - 1), y1 = (y + 1 == h) ? means.rows : std::min(2 * y + 2, means.rows);
    cv::Vec3f* o = out.ptr<cv::Vec3f>(y);
    const bool twoRows = y1 - y0 == 2;
    // The common case, a 2x2 block, without the general loop's bounds.
    const int inner = twoRows ? (means.cols % 2 == 0 ? w : w - 1) : 0;
    if (twoRows) {
      const float* a = means.ptr<float>(y0);
      const float* b = means.ptr<float>(y0 + 1);
      for (int x = 0; x < inner; ++x) {
        const int i = 6 * x;
        o[x] = cv::Vec3f(0.25f * (a[i] + a[i + 3] + b[i] + b[i + 3]), 0.25f * (a[i + 1] + a[i + 4] + b[i + 1] + b[i + 4]),
                         0.25f * (a[i + 2] + a[i + 5] + b[i + 2] + b[i + 5]));
      }
    }
    for (int x = inner; x < w; ++x) {
      const int x0 = std::min(2 * x, means.cols - 1), x1 = (x + 1 == w) ? means.cols : std::min(2 * x + 2, means.cols);
      cv::Vec3f sum(0, 0, 0);
      for (int yy = y0; yy < y1; ++yy) {
        const cv::Vec3f* row = means.ptr<cv::Vec3f>(yy);
        for (int xx = x0; xx < x1; ++xx) sum += row[xx];
      }
      o[x] = sum * (1.0f / float((y1 - y0) * (x1 - x0)));
    }
  }
  return out;
}

// The alpha code of a mean of unit normals, looked up by sqrt(1 - |mean|):
// fine where the variance is small, without a logarithm per texel.
class VarianceCodes {
public:
  VarianceCodes() {
    for (int i = 0; i < kSize; ++i) {
      const float q = float(i) / float(kSize - 1), length = 1.0f - q * q;
      codes_[std::size_t(i)] = cv::saturate_cast<uchar>(encodeNormalVariance(toksvigVariance(length)) * 255.0f);
    }
  }
  uchar operator()(float length) const {
    const float q = std::sqrt(std::clamp(1.0f - length, 0.0f, 1.0f));
    return codes_[std::size_t(q * float(kSize - 1) + 0.5f)];
  }

private:
  static constexpr int kSize = 4096;
  std::array<uchar, kSize> codes_{};
};

}  // namespace

cv::Mat encodeNormalTexels(const cv::Mat& means, bool withSpread) {
  CV_Assert(means.type() == CV_32FC3);
  static const VarianceCodes codes;
  const int rows = means.rows, cols = means.cols;
  cv::Mat rgba(rows, cols, CV_8UC4);
  for (int y = 0; y < rows; ++y) {
    const cv::Vec3f* m = means.ptr<cv::Vec3f>(y);
    cv::Vec4b* out = rgba.ptr<cv::Vec4b>(rows - 1 - y);
    for (int x = 0; x < cols; ++x)
      out[x] = cv::Vec4b(cv::saturate_cast<uchar>(m[x][0] * 127.5f + 127.5f), cv::saturate_cast<uchar>(m[x][1] * 127.5f + 127.5f),
                         cv::saturate_cast<uchar>(m[x][2] * 127.5f + 127.5f), withSpread ? codes(std::sqrt(m[x].dot(m[x]))) : uchar(0));
  }
  return rgba;
}

std::vector<cv::Mat> normalMipLevels(const cv::Mat& normals) {
  CV_Assert(normals.type() == CV_32FC3);
  std::vector<cv::Mat> levels;
  cv::Mat means = normals;
  while (means.cols > 1 || means.rows > 1) {
    means = halve(means);
    levels.push_back(encodeNormalTexels(means, true));
  }
  return levels;
}

}  // namespace skg
