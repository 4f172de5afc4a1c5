#pragma once
// Small operations on unit-normal images (CV_32FC3) shared by nodes.

#include <cmath>

#include <opencv2/core.hpp>

#include "nodes/common/Parallel.h"

namespace skg {

// n / |n|, or +Z (the flat normal) when n is shorter than minLength.
inline cv::Vec3f unitNormal(const cv::Vec3f& n, float minLength = 1e-6f) {
  const float len = std::sqrt(n.dot(n));
  return len > minLength ? n / len : cv::Vec3f(0, 0, 1);
}

// Every pixel back to unit length (after blending or resampling); zero
// vectors become +Z, the flat normal.
inline void renormalize(cv::Mat& normals) {
  forEachPixel<cv::Vec3f>(normals, [](cv::Vec3f& n) { n = unitNormal(n); });
}

}  // namespace skg
