#pragma once
// Height, displacement and cavity from a normal map: the slopes
// p = -n_x / n_z, q = -n_y / n_z (x right, y up) are integrated by solving
// the Poisson equation  laplacian(h) = div(p, q)  with Neumann borders, in the
// discrete cosine domain (Frankot-Chellappa on the mirror-extended map: the
// border need not tile, and does not ring). Slopes are taken at half-texel
// positions (the mean of the two texels an edge joins), where the 5-point
// Laplacian's divergence lives; the DCT diagonalises that Laplacian exactly,
// so the solution is the least-squares height of the given slopes.
//
// Mask-aware: slopes are zero across and outside the mask's border, so a
// hole or the background contributes no tilt; heights outside the mask are
// set to the mask's mean. Heights come out in millimetres: the slope times
// the texel size. n_z is clamped at 0.1 (84 deg): a normal past the horizon
// has no height-field slope.

#include <opencv2/core.hpp>

namespace skg {

struct HeightMaps {
  cv::Mat heightMm;  // CV_32FC1, mean 0 over the mask
  cv::Mat cavity;    // CV_32FC1 in [0, 1]: 0.5 flat, darker in pits and furrows
  double minMm = 0, maxMm = 0;  // over the mask
};

struct HeightOptions {
  double texelMm = 0.05;     // the width of a texel on the skin, mm
  double cavityRadius = 4;   // texels: the scale below which relief counts as cavity
};

// normals: CV_32FC3 unit; mask: empty or CV_8UC1 (non-zero = valid).
HeightMaps heightFromNormals(const cv::Mat& normals, const cv::Mat& mask, const HeightOptions& options);

// The Poisson step alone: integrates slope fields (height per texel along +x
// and along +y, y up) into a height per texel, least squares, Neumann borders.
cv::Mat integrateSlopes(const cv::Mat& p, const cv::Mat& q, const cv::Mat& mask);

// Cavity from a height field: 0.5 + (h - blur(h)) / (2 k), clamped to [0, 1],
// k the 99th percentile of |h - blur(h)| over the mask.
cv::Mat cavityFromHeight(const cv::Mat& height, const cv::Mat& mask, double radius);

}  // namespace skg
