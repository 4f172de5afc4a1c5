#pragma once
// Face regions in UV space (RegionMask) and the random curves CurveSpline
// joins them along (its spline: MultiresolutionSpline.h), as plain functions
// on cv::Mat.

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "graph_runtime/Parameter.h"

namespace skg {

// The paper's seven points placed for the default head's UV layout:
// forehead x2, nose, cheek x2, chin x2 (points sharing a name form one region).
std::vector<NamedPoint> defaultRegionPoints();

// Labels (CV_32SC1, -1 = none) of a width x height UV map. Each texel takes the
// region of its nearest point by weighted distance |p - x_i| / w_i, measured
// in texels (so distance follows the map's texel density, which the default
// head keeps nearly uniform over the face). Texels where `used` is 0 (the UV
// islands' complement, from the albedo's alpha) are labelled -1.
cv::Mat voronoiLabels(const std::vector<NamedPoint>& points, const std::vector<std::string>& regionNames, cv::Size size,
                      const cv::Mat& used);
// Distinct region names in first-appearance order.
std::vector<std::string> regionNamesOf(const std::vector<NamedPoint>& points);

// The random field the curves follow: fractal value noise (4 octaves,
// persistence 0.6), about unit amplitude and never above 1.6 in magnitude.
double curveNoise(std::uint64_t seed, double x, double y);

// Replaces every boundary between regions by a random curve: each texel takes
// the label found at its position displaced by a smooth random field of the
// given amplitude and wavelength (texels): (x, y) + amplitude *
// (curveNoise(seed, x / wavelength, y / wavelength), curveNoise(seed + 17, ...)),
// rounded and clamped to the map; a lookup that lands on -1 keeps the texel's
// own label. Texels labelled -1 stay -1.
cv::Mat curveLabels(const cv::Mat& labels, std::uint64_t seed, double amplitude, double wavelength);

// ID-map colours, 8-bit sRGB, one per region index: the primaries and
// secondaries first (what compositors' colour pickers and Substance's ID
// masks select best), then further hues spaced by the golden angle, all
// distinct; texels of no region are black.
std::vector<cv::Vec3b> regionIdPalette(std::size_t regions);
// The labels as a colour ID image: linear float RGB whose 8-bit sRGB encoding
// is exactly the palette (so a PNG written at 8 bits holds the palette's values).
cv::Mat regionIdImage(const cv::Mat& labels, std::size_t regions);

// A region's mask (CV_8UC1), optionally grown by `margin` texels.
cv::Mat regionMask(const cv::Mat& labels, int label, int margin);

// Length in texels of the boundaries between different regions (4-neighbour
// label changes, both labels >= 0).
double boundaryLength(const cv::Mat& labels);

}  // namespace skg
