#pragma once
// Layering a detail normal map over a base normal map, and scaling a map's
// strength, on unit-normal images (CV_32FC3).
//
// - Reoriented normal mapping (Barre-Brisebois & Hill 2012): the detail is
//   rotated by the rotation taking +Z to the base normal,
//   t = b + (0,0,1), u = d * (-1,-1,1), r = t (t.u) / t.z - u. A flat base
//   returns the detail, a flat detail the base, exactly; detail keeps its
//   depth on steep bases.
// - Whiteout: normalize(b.xy + d.xy, b.z d.z), a cheaper approximation.
// - Linear: normalize(b + d), the naive average, for comparison (flattens).
// Strength scales the detail's tilt before blending: d' = normalize(s d.x,
// s d.y, d.z) (0: no detail, 1: as given, 2: twice the slopes); an optional
// per-texel weight multiplies it.

#include <opencv2/core.hpp>

namespace skg {

enum class NormalBlendMode { Reoriented, Whiteout, Linear };

// base and detail: the same size; weight: empty or CV_32FC1 of that size.
cv::Mat blendNormals(const cv::Mat& base, const cv::Mat& detail, NormalBlendMode mode, float strength, const cv::Mat& weight = {});

// normalize(s n.x, s n.y, n.z) per texel.
cv::Mat scaleNormalStrength(const cv::Mat& normals, float strength);

// Resampled to `size` (bilinear, or area when shrinking) and renormalised.
cv::Mat resizeNormals(const cv::Mat& normals, cv::Size size);

}  // namespace skg
