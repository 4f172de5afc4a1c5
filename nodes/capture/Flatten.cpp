#include "Flatten.h"

#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "nodes/common/Parallel.h"

namespace skg {

cv::Mat flattenNormals(const cv::Mat& normals, const cv::Mat& mask, int block) {
  if (normals.type() != CV_32FC3) throw std::invalid_argument("flatten: normals must be float32 xyz");
  if (block < 1) throw std::invalid_argument("flatten: the block must be at least 1 pixel");
  if (!mask.empty() && (mask.type() != CV_8UC1 || mask.size() != normals.size()))
    throw std::invalid_argument("flatten: the mask must be 8-bit and the size of the normals");
  const cv::Size k(block, block);
  cv::Mat sum, count;
  if (mask.empty()) {
    cv::boxFilter(normals, sum, CV_32F, k, cv::Point(-1, -1), false, cv::BORDER_CONSTANT);
  } else {
    cv::Mat masked(normals.size(), CV_32FC3, cv::Scalar::all(0));
    normals.copyTo(masked, mask);
    cv::boxFilter(masked, sum, CV_32F, k, cv::Point(-1, -1), false, cv::BORDER_CONSTANT);
  }
  // With a constant border the window sum of the normals points the same way
  // as their mean: normalising it is enough, no count is needed.
  cv::Mat out(normals.size(), CV_32FC3);
  skg::parallelFor(cv::Range(0, normals.rows), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      const cv::Vec3f* n = normals.ptr<cv::Vec3f>(y);
      const cv::Vec3f* s = sum.ptr<cv::Vec3f>(y);
      const unsigned char* m = mask.empty() ? nullptr : mask.ptr<unsigned char>(y);
      cv::Vec3f* o = out.ptr<cv::Vec3f>(y);
      for (int x = 0; x < normals.cols; ++x) {
        if (m && !m[x]) {
          o[x] = cv::Vec3f(0, 0, 1);
          continue;
        }
        const float len2 = s[x].dot(s[x]);
        if (!(len2 > 1e-20f)) {
          o[x] = n[x];
          continue;
        }
        o[x] = rotateMeanToZ(s[x] * (1.0f / std::sqrt(len2)), n[x]);
      }
    }
  });
  return out;
}

}  // namespace skg
