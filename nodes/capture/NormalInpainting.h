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

// Confidence in a solved normal from how well the reflectance model explains
// the samples the fit used: 1 / (1 + (sigma / (kConfidenceResidual * albedo))^2),
// so a pixel whose residual is 5 % of its albedo has confidence 0.5; 0 where
// the pixel was filled or lies outside the region. sigma is the RMS residual,
// or, given how many samples each fit used (`samplesUsed`, CV_8UC1), its
// unbiased estimate RMS * sqrt(k / (k - 3)): three samples fit any normal
// exactly, so a fit of exactly three says nothing and gets 0.5.
inline constexpr float kConfidenceResidual = 0.05f;
cv::Mat fitConfidence(const cv::Mat& residual, const cv::Mat& albedo, const cv::Mat& solved, const cv::Mat& samplesUsed = {});

// Regularises the normals the capture explains poorly (inter-reflections in
// deep folds, cast-shadow penumbrae, the fit of three samples): each pixel of
// the region with confidence c below kReliableConfidence (a residual above
// 5 % of the albedo: more wrong than right) becomes the minimiser of
// w |n - n_fit|^2 + sum over its 4 neighbours |n - n_q|^2 with
// w = (c / (kReliableConfidence - c))^2, so its own fit weighs more the
// nearer it is to reliable (c = 0.25: as much as one neighbour; c = 0.4: 16)
// and a filled pixel (c = 0) follows its neighbours alone. Pixels at or above
// kReliableConfidence, and so the fine structure of a clean capture, are left
// exactly as they are.
// Red-black Gauss-Seidel, `iterations` sweeps over the unreliable pixels
// only. Returns how many pixels were regularised.
inline constexpr float kReliableConfidence = 0.5f;
int regularizeUnreliable(cv::Mat& normals, const cv::Mat& confidence, const cv::Mat& region, int iterations = 100);

}  // namespace skg
