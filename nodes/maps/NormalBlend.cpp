#include "NormalBlend.h"

#include <cmath>
#include <stdexcept>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "common/NormalMaps.h"
#include "nodes/common/Parallel.h"

namespace skg {
namespace {

// Blends and scalings of unit vectors: only an exact cancellation is degenerate.
constexpr float kMinLength = 1e-12f;

inline cv::Vec3f unit(const cv::Vec3f& v) { return unitNormal(v, kMinLength); }

inline cv::Vec3f blendOne(const cv::Vec3f& b, cv::Vec3f d, NormalBlendMode mode, float s) {
  d = unit(cv::Vec3f(s * d[0], s * d[1], d[2]));
  switch (mode) {
    case NormalBlendMode::Reoriented: {
      const cv::Vec3f t(b[0], b[1], b[2] + 1.0f), u(-d[0], -d[1], d[2]);
      // t.z >= 1 for any upper-hemisphere base; a base pointing straight down has no rotation to it.
      if (t[2] < 1e-6f) return d;
      return unit(t * (t.dot(u) / t[2]) - u);
    }
    case NormalBlendMode::Whiteout: return unit(cv::Vec3f(b[0] + d[0], b[1] + d[1], b[2] * d[2]));
    case NormalBlendMode::Linear: return unit(b + d);
  }
  return b;
}

}  // namespace

cv::Mat blendNormals(const cv::Mat& base, const cv::Mat& detail, NormalBlendMode mode, float strength, const cv::Mat& weight) {
  if (base.type() != CV_32FC3 || detail.type() != CV_32FC3 || base.size() != detail.size())
    throw std::invalid_argument("base and detail must be unit normals (float32 xyz) of one size");
  if (!weight.empty() && (weight.type() != CV_32FC1 || weight.size() != base.size()))
    throw std::invalid_argument("the weight must be one float channel the size of the maps");
  cv::Mat out(base.size(), CV_32FC3);
  skg::parallelFor(cv::Range(0, base.rows), [&](const cv::Range& r) {
    for (int y = r.start; y < r.end; ++y) {
      const cv::Vec3f* b = base.ptr<cv::Vec3f>(y);
      const cv::Vec3f* d = detail.ptr<cv::Vec3f>(y);
      const float* w = weight.empty() ? nullptr : weight.ptr<float>(y);
      cv::Vec3f* o = out.ptr<cv::Vec3f>(y);
      for (int x = 0; x < base.cols; ++x) o[x] = blendOne(b[x], d[x], mode, w ? strength * w[x] : strength);
    }
  });
  return out;
}

cv::Mat scaleNormalStrength(const cv::Mat& normals, float s) {
  if (normals.type() != CV_32FC3) throw std::invalid_argument("normals must be float32 xyz");
  cv::Mat out(normals.size(), CV_32FC3);
  skg::parallelFor(cv::Range(0, normals.rows), [&](const cv::Range& r) {
    for (int y = r.start; y < r.end; ++y) {
      const cv::Vec3f* n = normals.ptr<cv::Vec3f>(y);
      cv::Vec3f* o = out.ptr<cv::Vec3f>(y);
      for (int x = 0; x < normals.cols; ++x) o[x] = unit(cv::Vec3f(s * n[x][0], s * n[x][1], n[x][2]));
    }
  });
  return out;
}

cv::Mat resizeNormals(const cv::Mat& normals, cv::Size size) {
  if (normals.size() == size) return normals.clone();
  cv::Mat out;
  const bool shrink = size.width < normals.cols || size.height < normals.rows;
  cv::resize(normals, out, size, 0, 0, shrink ? cv::INTER_AREA : cv::INTER_LINEAR);
  renormalize(out);
  return out;
}

}  // namespace skg
