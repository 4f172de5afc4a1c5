#pragma once
// The Lafortune lobes tabulated for the per-pixel shader.
//
// An isotropic Lafortune BRDF sees the two directions only through
// xy = u.v - u_z v_z and zz = u_z v_z, that is through the cosines between
// u and v (u.v = xy + zz) and between u and v's mirror image about the
// normal (2 u_z v_z - u.v = zz - xy). Each channel's sum of the three lobes
// is therefore a function of two cosines, on [-1, 1]^2, and every pair of
// directions lands inside that square (axes along xy and zz would leave half
// of a square table unused). The table holds the sum's log2 on a size x size
// grid, texel centres on the square's edges (columns: u.v from -1, rows: the
// mirror cosine from -1), and the shader takes exp2 of a bilinear lookup: one fetch
// and three exp2 where the lobes took nine pow, which on llvmpipe were a
// third of a 640x480 frame's instructions. The logarithm is what is
// tabulated because it is smooth (n log b) where a lobe matters, where b^64
// itself is sharp: 256^2 texels stay within a fraction of a percent of the
// analytic lobes (tests/preview/test_lobe_table.cpp states the bound).
// A lobe whose base is <= 0 adds 0; a sum of 0 is stored as kLobeTableFloorLog2.

#include <vector>

#include <glm/glm.hpp>

#include "Lafortune.h"

namespace skg {

inline constexpr float kLobeTableFloorLog2 = -40.0f;

struct LobeTable {
  int size = 0;
  // size * size texels, row-major, RGBA with A = 0: the GPU texture's layout
  // (llvmpipe fetches a 16-byte texel in one load, a 12-byte one channel by channel).
  std::vector<float> log2Rgba;
};

// Tabulates brdf's lobes (parallel over rows; about 3 ms at 256 on 2 cores).
LobeTable tabulateLobes(const LafortuneBrdf& brdf, int size = 256);

// The summed lobes for unit u, v about the normal n, as the GPU's bilinear sampler reads them.
glm::vec3 lookUpLobes(const LobeTable& table, const glm::vec3& u, const glm::vec3& v, const glm::vec3& n);

// The texture coordinate of a cosine: scale * cosine + 0.5.
inline float lobeTableScale(int size) { return float(size - 1) / float(2 * size); }

}  // namespace skg
