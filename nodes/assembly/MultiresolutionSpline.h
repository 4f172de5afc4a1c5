#pragma once
// Burt & Adelson's multiresolution spline ("A Multiresolution Spline With
// Application to Image Mosaics", 1983) of K normal maps under a label map,
// as CurveSpline uses it.

#include <vector>

#include <opencv2/core.hpp>

namespace skg {

// images: K CV_32FC3 unit normal maps of one size; labels: CV_32SC1 of that
// size, k >= 0 takes images[k], -1 marks texels no region uses. Laplacian
// pyramids of the images, Gaussian pyramids of the region masks, blended
// level by level (divided by the masks' sum, which is 1 inside the used
// texels), collapsed and renormalised. The transition widens with the
// level, so fine pores do not ghost and coarse slopes do not step.
// levels = 0: automatic (down to 16 texels on the short side, at most 7).
//
// How it is fast (same arithmetic, in the same order, as the textbook
// formulation, so the same pixels: tests/nodes/test_multiresolution_spline.cpp
// compares them with a direct implementation):
//  - at level 0 the masks are 0 or 1, so nothing is blended there: a texel
//    of region k takes k's Laplacian, computed from k's image and the
//    expansion of its level 1, and no full-size mask, Laplacian or product
//    is ever made per region;
//  - levels 1 and up (a third of the pixels of level 0 together) are blended
//    only where a region's mask is not 0, in fused loops over rows on all
//    cores;
//  - buffers are reused from region to region (ImageAllocator.h recycles
//    the rest), so the page faults that dominated the textbook version's
//    8 s at 4096x2048 are gone.
cv::Mat multiresolutionSpline(const std::vector<cv::Mat>& images, const cv::Mat& labels, int levels);

// The automatic level count for a map of `size`.
int splineLevels(cv::Size size);

}  // namespace skg
