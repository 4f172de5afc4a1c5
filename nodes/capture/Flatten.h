#pragma once
// The paper's flattening: keep only the fine structure of a normal map taken
// from a curved mold. Each pixel's normal is rotated by the rotation that
// takes the mean normal of the block x block window centred on it to +Z.

#include <opencv2/core.hpp>

namespace skg {

// normals: CV_32FC3 unit; mask: empty or CV_8UC1 (0 = ignore). The window mean
// uses box filters (O(1) per pixel whatever the block) over the masked pixels
// only, and is truncated at the image border rather than mirrored, so borders
// get the mean of what is really there. Outside the mask: (0, 0, 1).
cv::Mat flattenNormals(const cv::Mat& normals, const cv::Mat& mask, int block);

// The rotation taking unit m to +Z, applied to n (Rodrigues, no matrix formed).
inline cv::Vec3f rotateMeanToZ(const cv::Vec3f& m, const cv::Vec3f& n) {
  // v = m x z = (m.y, -m.x, 0), c = m.z; R n = c n + v x n + v (v.n) / (1 + c).
  const float c = m[2];
  if (c <= -0.999f) return n;
  const float vx = m[1], vy = -m[0];
  const float k = (vx * n[0] + vy * n[1]) / (1.0f + c);
  return {c * n[0] + vy * n[2] + vx * k, c * n[1] - vx * n[2] + vy * k, c * n[2] + vx * n[1] - vy * n[0]};
}

}  // namespace skg
