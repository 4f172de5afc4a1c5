#pragma once
// Burt & Adelson's multiresolution spline ("A Multiresolution Spline With
// Application to Image Mosaics", 1983) of K normal maps under a label map,
// as CurveSpline uses it.

#include <vector>

#include <opencv2/core.hpp>

#include "graph_runtime/TileGrid.h"

namespace skg {

// images: K CV_32FC3 unit normal maps of one size; labels: CV_32SC1 of that
// size, k >= 0 takes images[k], -1 marks texels no region uses. Laplacian
// pyramids of the images, Gaussian pyramids of the region masks, blended
// level by level (divided by the masks' sum, which is 1 inside the used
// texels), collapsed and renormalised. The transition widens with the
// level, so fine pores do not ghost and coarse slopes do not step.
// levels = 0: automatic (down to 16 texels on the short side, at most 7).
//
// Computed as a sum of shares, one per region (below): the pyramid, the
// blend and the collapse are linear, so the spline is the sum over regions
// of each region's Laplacian pyramid times its mask pyramid over the
// weights, collapsed on its own. A share depends on one image and the
// labels only, and is zero beyond the region's reach (the region grown by
// the coarsest level's support), so after an edit to one region only its
// share and the tiles it reaches are computed again (CurveSpline keeps the
// rest as partial results). The sum differs from collapsing the summed
// pyramid by float rounding only (at most 1e-6 here; tested against the
// textbook formulation).
//
// How it is fast: at level 0 the masks are 0 or 1, so nothing is blended
// there (a texel of region k takes k's Laplacian, image - expand(level 1));
// levels 1 and up (a third of level 0's pixels together) are blended only
// where the region's mask is not 0, in fused loops over rows on all cores;
// buffers come from the image pool (ImageAllocator.h), so the page faults
// that dominated the textbook version's 8 s at 4096x2048 are gone.
cv::Mat multiresolutionSpline(const std::vector<cv::Mat>& images, const cv::Mat& labels, int levels);

constexpr int kSplineTile = 128;  // texels a side of a share's and the output's tiles

// The blend's denominators: the Gaussian pyramid of the used texels
// (labels >= 0), levels 1 and up.
struct SplineWeights {
  int levels = 1;
  std::vector<cv::Mat> weight;  // [l] for l >= 1, CV_32FC1
};
SplineWeights splineWeights(const cv::Mat& labels, int levels);

// One region's share, kept as the kSplineTile-square tiles where it is not
// zero (tile t = row-major index over the map's tile grid; edge tiles are
// padded with zeros).
struct SplineShare {
  cv::Size size;
  std::vector<cv::Mat> tile;  // CV_32FC3 kSplineTile-square, or empty where the share is zero
  bool has(int t) const { return !tile[static_cast<std::size_t>(t)].empty(); }
  const cv::Vec3f* row(int t, int y) const { return tile[static_cast<std::size_t>(t)].ptr<cv::Vec3f>(y); }
  std::size_t bytes() const {
    std::size_t n = tile.size() * sizeof(cv::Mat);
    for (const cv::Mat& m : tile) n += m.total() * m.elemSize();
    return n;
  }
};
SplineShare splineShare(const cv::Mat& image, const cv::Mat& labels, int region, const SplineWeights& weights);

// The tiles of shares and of the output over a map of `size`.
inline TileGrid splineTileGrid(cv::Size size) { return {size, kSplineTile}; }
// Output tile `tile`: the shares summed in region order, renormalised, into
// `out` (the whole map's matrix) at the tile's place.
void sumSharesIntoTile(const std::vector<const SplineShare*>& shares, int tile, cv::Mat& out);

// The automatic level count for a map of `size`.
int splineLevels(cv::Size size);

}  // namespace skg
