#include "HeightFromNormals.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "nodes/common/Parallel.h"

namespace skg {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool inside(const cv::Mat& mask, int r, int c) { return mask.empty() || mask.at<std::uint8_t>(r, c) != 0; }

}  // namespace

cv::Mat integrateSlopes(const cv::Mat& p, const cv::Mat& q, const cv::Mat& mask) {
  const int H = p.rows, W = p.cols;
  // cv::dct takes even sizes: an odd map is solved one texel larger (the
  // extra row or column has zero slopes) and cropped.
  const int He = H + (H & 1), We = W + (W & 1);
  cv::Mat div(He, We, CV_32F, cv::Scalar(0));
  // gx(r, c) = h(r, c + 1) - h(r, c); gy(r, c) = h(r + 1, c) - h(r, c) with
  // rows growing downward (y up, so the row slope is -q).
  skg::parallelFor(cv::Range(0, H), [&](const cv::Range& range) {
    for (int r = range.start; r < range.end; ++r) {
      const float* pr = p.ptr<float>(r);
      const float* qr = q.ptr<float>(r);
      const float* qn = q.ptr<float>(std::min(r + 1, H - 1));
      const float* qp = q.ptr<float>(std::max(r - 1, 0));
      float* d = div.ptr<float>(r);
      for (int c = 0; c < W; ++c) {
        if (!inside(mask, r, c)) continue;
        float sum = 0;
        if (c + 1 < W && inside(mask, r, c + 1)) sum += 0.5f * (pr[c] + pr[c + 1]);
        if (c > 0 && inside(mask, r, c - 1)) sum -= 0.5f * (pr[c] + pr[c - 1]);
        if (r + 1 < H && inside(mask, r + 1, c)) sum += -0.5f * (qr[c] + qn[c]);
        if (r > 0 && inside(mask, r - 1, c)) sum -= -0.5f * (qr[c] + qp[c]);
        d[c] = sum;
      }
    }
  });
  cv::Mat spectrum;
  cv::dct(div, spectrum);
  std::vector<float> cx(We), cy(He);
  for (int k = 0; k < We; ++k) cx[k] = static_cast<float>(2.0 * std::cos(kPi * k / We) - 2.0);
  for (int l = 0; l < He; ++l) cy[l] = static_cast<float>(2.0 * std::cos(kPi * l / He) - 2.0);
  skg::parallelFor(cv::Range(0, He), [&](const cv::Range& range) {
    for (int l = range.start; l < range.end; ++l) {
      float* s = spectrum.ptr<float>(l);
      for (int k = 0; k < We; ++k) {
        const float lambda = cx[k] + cy[l];
        s[k] = (k == 0 && l == 0) ? 0.0f : s[k] / lambda;
      }
    }
  });
  cv::Mat height;
  cv::idct(spectrum, height);
  return height(cv::Rect(0, 0, W, H)).clone();
}

cv::Mat cavityFromHeight(const cv::Mat& height, const cv::Mat& mask, double radius) {
  cv::Mat blurred, detail;
  cv::GaussianBlur(height, blurred, cv::Size(0, 0), std::max(0.5, radius), 0, cv::BORDER_REFLECT);
  detail = height - blurred;
  std::vector<float> magnitudes;
  magnitudes.reserve(detail.total() / 16 + 1);
  for (int r = 0; r < detail.rows; r += 2)
    for (int c = 0; c < detail.cols; c += 2)
      if (inside(mask, r, c)) magnitudes.push_back(std::abs(detail.at<float>(r, c)));
  float k = 0;
  if (!magnitudes.empty()) {
    auto nth = magnitudes.begin() + static_cast<std::ptrdiff_t>(magnitudes.size() * 99 / 100);
    std::nth_element(magnitudes.begin(), nth, magnitudes.end());
    k = *nth;
  }
  cv::Mat cavity;
  detail.convertTo(cavity, CV_32F, k > 0 ? 0.5 / k : 0.0, 0.5);
  cv::min(cv::max(cavity, 0.0), 1.0, cavity);
  if (!mask.empty()) cavity.setTo(0.5, mask == 0);
  return cavity;
}

HeightMaps heightFromNormals(const cv::Mat& normals, const cv::Mat& mask, const HeightOptions& o) {
  if (normals.empty() || normals.type() != CV_32FC3) throw std::invalid_argument("normals must be float32 xyz");
  if (!mask.empty() && (mask.type() != CV_8UC1 || mask.size() != normals.size()))
    throw std::invalid_argument("the mask must be 8-bit, one channel, the size of the normals");
  if (!(o.texelMm > 0) || !std::isfinite(o.texelMm)) throw std::invalid_argument("the texel size must be positive");
  cv::Mat p(normals.size(), CV_32F), q(normals.size(), CV_32F);
  const float scale = static_cast<float>(o.texelMm);
  skg::parallelFor(cv::Range(0, normals.rows), [&](const cv::Range& range) {
    for (int r = range.start; r < range.end; ++r) {
      const cv::Vec3f* n = normals.ptr<cv::Vec3f>(r);
      float* pr = p.ptr<float>(r);
      float* qr = q.ptr<float>(r);
      for (int c = 0; c < normals.cols; ++c) {
        const float nz = std::max(n[c][2], 0.1f);
        pr[c] = -n[c][0] / nz * scale;
        qr[c] = -n[c][1] / nz * scale;
      }
    }
  });
  HeightMaps out;
  out.heightMm = integrateSlopes(p, q, mask);
  const cv::Scalar mean = cv::mean(out.heightMm, mask.empty() ? cv::noArray() : mask);
  out.heightMm -= mean[0];
  if (!mask.empty()) out.heightMm.setTo(0.0, mask == 0);
  cv::minMaxLoc(out.heightMm, &out.minMm, &out.maxMm, nullptr, nullptr, mask.empty() ? cv::noArray() : mask);
  out.cavity = cavityFromHeight(out.heightMm, mask, o.cavityRadius);
  return out;
}

}  // namespace skg
