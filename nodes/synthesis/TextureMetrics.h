#pragma once
// How close a grown normal map is to its exemplar, without a neural network
// (design notes, "Measuring a grown map against its exemplar"). Each metric
// is a plain function on unit-normal maps (CV_32FC3).

#include <opencv2/core.hpp>

namespace skg {

// Per channel, L1 distance of 32-bin normalised histograms over [-1, 1]
// (0 = identical, 2 = disjoint), averaged over x, y, z.
double histogramL1(const cv::Mat& a, const cv::Mat& b);

// RMS over frequency bins and the x, y channels of log10(P_a / P_b), where P
// is the radially averaged power spectrum (Welch: mean over half-overlapping
// Hann-windowed tiles of `tile` pixels, each with its mean removed).
double powerSpectrumDistance(const cv::Mat& a, const cv::Mat& b, int tile = 64);

// Connected blobs (8-connected) where the normal's z < zThreshold with at
// least minArea pixels, per 1000 pixels.
double poreDensity(const cv::Mat& normals, double zThreshold = 0.93, int minArea = 3);

// Share of the exemplar's cell x cell cells that are the nearest-neighbour
// source of at least one patch x patch output patch (sampled every `stride`
// output pixels); low = the output reuses a small part of the exemplar.
// Neighbourhoods are compared after a PCA to 16 dimensions, the search is a
// randomised k-d forest (exact enough for a share of cells).
double exemplarCoverage(const cv::Mat& exemplar, const cv::Mat& output, int patch = 7, int cell = 8, int stride = 4);

// Largest normalised autocorrelation of the output at lags >= minLag (in x
// or y), up to half the image; unbiased (divided by the overlap), averaged
// over the x and y channels. About 1 for a tiling, near 0 for noise.
double repetition(const cv::Mat& output, int minLag = 8);

struct TextureReport {
  double histL1 = 0, psd = 0, poreDensityExemplar = 0, poreDensityOutput = 0, coverage = 0, repetition = 0;
  double poreDensityRatio() const { return poreDensityExemplar > 0 ? poreDensityOutput / poreDensityExemplar : 0.0; }
};
TextureReport measureTexture(const cv::Mat& exemplar, const cv::Mat& output);

}  // namespace skg
