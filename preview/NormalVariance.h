#pragma once
// The normal map's mip chain with the spread of the normals each texel
// averages, for specular anti-aliasing (Toksvig 2005).
//
// Averaging unit normals shortens them: a mip texel covering normals that
// spread holds a mean |N| < 1, and Toksvig's variance s2 = (1 - |N|) / |N|
// says by how much a specular lobe seen through that texel must widen
// (LobeTable.h). Measured from the 8-bit texels the GPU filters, |N| would
// carry the quantisation's error of about 1/255 (s2 ~ 0.005 at full
// resolution, enough to halve the exponent of skin's sharp lobe); so each
// level's variance is computed here in float from the mean of the level-0
// unit normals the texel covers and stored in the texel's alpha, encoded as
// log(1 + s2 / kNormalVarianceKnee) / log(1 + kMaxNormalVariance / kNormalVarianceKnee):
// fine where the lobes are sensitive and a constant ratio of widening per code above the knee.
// The rgb of level k is that mean, (m + 1) / 2, as glGenerateMipmap would give.

#include <algorithm>
#include <vector>

#include <opencv2/core.hpp>

namespace skg {

// Beyond it (|N| < 0.5) every lobe of skin is already as broad as it gets.
inline constexpr float kMaxNormalVariance = 1.0f;
// Below it, skin's sharpest lobe (n 64, spread about 2.9) widens by less than 40 %.
inline constexpr float kNormalVarianceKnee = 0.002f;

inline float toksvigVariance(float meanLength) { return meanLength > 0.0f ? (1.0f - std::min(meanLength, 1.0f)) / meanLength : kMaxNormalVariance; }
// The von Mises-Fisher concentration of a spread of normals whose mean is
// 1 / (1 + s2) long, as Toksvig's s2 says: its mean length A(k) = coth k - 1/k
// is 1 - 1/k to within e^-2k, so k = (1 + s2) / s2 (and 1/k, the per-axis
// angular variance, is s2 / (1 + s2)). The tables that model the spread
// (LobeTable.h) use it, so that their mean normal is the texel's.
inline double spreadConcentration(double variance) { return (1.0 + variance) / variance; }
float encodeNormalVariance(float variance);  // to [0, 1]
float decodeNormalVariance(float encoded);

// One level as the GPU gets it: RGBA8 with rows bottom-up (GL's order), rgb
// (m + 1) / 2 of the means, alpha their encoded variance (withSpread) or 0
// (level 0: the unit normals themselves do not spread). One pass that
// encodes and flips, on the calling thread.
cv::Mat encodeNormalTexels(const cv::Mat& means, bool withSpread);

// Levels 1.. of the chain (level 0, the unit normals themselves, has alpha 0)
// as RGBA8 with rows bottom-up (GL's order), each half the size of the one
// before (2x2 means; an odd last row or column folded into its neighbour's
// texel) down to 1x1. `normals`: CV_32FC3 unit normals, row 0 at the top.
// On the calling thread on purpose (PreviewRenderer::setNormalMap's comment).
std::vector<cv::Mat> normalMipLevels(const cv::Mat& normals);

}  // namespace skg
