#pragma once
// Small operations on unit-normal images (CV_32FC3) shared by nodes.

#include <cmath>

#include <opencv2/core.hpp>

namespace skg {

// Every pixel back to unit length (after blending or resampling); zero
// vectors become +Z, the flat normal.
inline void renormalize(cv::Mat& normals) {
  normals.forEach<cv::Vec3f>([](cv::Vec3f& n, const int*) {
    const float len = std::sqrt(n.dot(n));
    n = len > 1e-6f ? n / len : cv::Vec3f(0, 0, 1);
  });
}

}  // namespace skg
