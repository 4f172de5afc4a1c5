#include "NormalEncoding.h"

#include <cmath>

#include "nodes/common/Parallel.h"

namespace skg {
namespace {

template <class F>
cv::Mat mapToNormals(const cv::Mat& src, F f) {
  CV_Assert(src.depth() == CV_32F && src.channels() >= 3);
  cv::Mat out(src.size(), CV_32FC3);
  const int ch = src.channels();
  skg::parallelFor(cv::Range(0, src.rows), [&](const cv::Range& r) {
    for (int y = r.start; y < r.end; ++y) {
      const float* s = src.ptr<float>(y);
      cv::Vec3f* d = out.ptr<cv::Vec3f>(y);
      for (int x = 0; x < src.cols; ++x) d[x] = f(cv::Vec3f(s[x * ch], s[x * ch + 1], s[x * ch + 2]));
    }
  });
  return out;
}

cv::Vec3f unit(cv::Vec3f v) {
  const float len = std::sqrt(v.dot(v));
  return len > 1e-12f ? v / len : cv::Vec3f(0.0f, 0.0f, 1.0f);
}

}  // namespace

cv::Mat encodeNormals(const cv::Mat& normals, NormalConvention convention) {
  const float ySign = convention == NormalConvention::DirectX ? -1.0f : 1.0f;
  return mapToNormals(normals, [ySign](cv::Vec3f n) {
    return cv::Vec3f(n[0] * 0.5f + 0.5f, ySign * n[1] * 0.5f + 0.5f, n[2] * 0.5f + 0.5f);
  });
}

cv::Mat decodeNormals(const cv::Mat& encoded, NormalConvention convention) {
  const float ySign = convention == NormalConvention::DirectX ? -1.0f : 1.0f;
  return mapToNormals(encoded, [ySign](cv::Vec3f e) {
    return unit(cv::Vec3f(e[0] * 2.0f - 1.0f, ySign * (e[1] * 2.0f - 1.0f), e[2] * 2.0f - 1.0f));
  });
}

cv::Mat normalizeNormals(const cv::Mat& xyz, NormalConvention convention) {
  const float ySign = convention == NormalConvention::DirectX ? -1.0f : 1.0f;
  return mapToNormals(xyz, [ySign](cv::Vec3f n) { return unit(cv::Vec3f(n[0], ySign * n[1], n[2])); });
}

}  // namespace skg
