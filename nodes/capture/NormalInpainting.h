#pragma once
// Filling the pixels photometric stereo could not solve (fewer than three
// usable samples: shadowed or saturated under most lights) from their
// neighbours, instead of setting them flat: a flat (0, 0, 1) in a tilted
// region is tens of degrees wrong, a smooth continuation of the surround a
// few. And the confidence output that says which pixels were filled.

#include <opencv2/core.hpp>

namespace skg {

// Fills the pixels of `region` that are not `known` (both CV_8UC1, non-zero =
// set) with a smooth continuation of the known ones: push-pull over an image
// pyramid (each level the weighted mean of the known pixels below it, every
// unknown pixel then read from the nearest level that covers it, bilinearly),
// then Laplace smoothing of the filled pixels alone with the known ones as
// the boundary (a harmonic fill). Any number of float channels; iterative,
// O(pixels). Pixels outside the region are untouched; with no known pixel at
// all nothing is filled. Returns how many pixels were filled.
int fillFromNeighbours(cv::Mat& image, const cv::Mat& known, const cv::Mat& region, int smoothingIterations = 40);

// The same for a unit normal map (CV_32FC3): filled, then renormalised.
int inpaintNormals(cv::Mat& normals, const cv::Mat& known, const cv::Mat& region);

// Confidence in a solved normal from how well the Lambertian fit explains the
// samples it used: 1 / (1 + (residual / (kConfidenceResidual * albedo))^2),
// so a pixel whose RMS residual is 5 % of its albedo has confidence 0.5;
// 0 where the pixel was filled or lies outside the region.
inline constexpr float kConfidenceResidual = 0.05f;
cv::Mat fitConfidence(const cv::Mat& residual, const cv::Mat& albedo, const cv::Mat& solved);

}  // namespace skg
