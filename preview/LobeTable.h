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
//
// Specular anti-aliasing (Toksvig 2005) adds a third axis: layers of the
// same table for a spread of the normal inside the pixel's footprint
// (NormalVariance.h: the variance s2 = (1 - |N|) / |N| of the mip level's
// averaged normal; a von Mises-Fisher spread of concentration
// k = (1 + s2) / s2 has that mean length). Tilting the normal by d turns
// the mirror direction R(v) by 2d and leaves u.v alone, so over the
// footprint the table's second cosine u.R(v) spreads as if R(v) were drawn
// about its mean with per-axis variance 4 / k, while the first stays: each
// layer is the lobes convolved, at every u.v, with a von Mises-Fisher
// kernel of concentration k / 4 about the mirror direction (a zonal
// convolution: the kernel over the angle to R(v) is
// I0(k sin t sin t') exp(k cos t cos t') sin t'). That keeps each lobe's
// energy and dims and widens the mirror-like lobes (1 and 2 of skin) as
// Toksvig's s' = s / (1 + s s2) does for Phong. (Across the plane of the
// normal and the view the mirror direction turns less; the shader reads the
// layers at a narrowed variance, and gives the lobes of u.v alone, which no
// spread blurs, a table of their own: PrefilteredLobes.h.) Layer k holds the
// s2 whose encoding (NormalVariance.h) is k / (layers - 1), the normal map's
// alpha, so that the shader's layer coordinate is that alpha itself; layer 0
// is the lobes themselves.

#include <vector>

#include <glm/glm.hpp>

#include "Lafortune.h"

namespace skg {

inline constexpr float kLobeTableFloorLog2 = -40.0f;
inline constexpr int kLobeTableLayers = 16;  // the renderer's variance layers (kLobeTableLayers x 256^2 x 16 bytes)

struct LobeTable {
  int size = 0;
  int layers = 1;
  // layers * size * size texels, layer-major then row-major, RGBA with A = 0:
  // the GPU texture's layout (llvmpipe fetches a 16-byte texel in one load,
  // a 12-byte one channel by channel).
  std::vector<float> log2Rgba;
};

// Tabulates brdf's lobes (parallel over rows; about 3 ms at 256 on 2 cores, and
// the layers above the first by one matrix product each).
LobeTable tabulateLobes(const LafortuneBrdf& brdf, int size = 256, int layers = 1);

// The summed lobes for unit u, v about the normal n, as the GPU's sampler
// reads them; `variance` selects (and blends) the layers of a layered table.
glm::vec3 lookUpLobes(const LobeTable& table, const glm::vec3& u, const glm::vec3& v, const glm::vec3& n, float variance = 0.0f);

// The texture coordinate of a cosine: scale * cosine + 0.5.
inline float lobeTableScale(int size) { return float(size - 1) / float(2 * size); }

// The normal variance layer k of a table of `layers` holds.
float lobeTableLayerVariance(int layer, int layers);

// The diffuse's clamped cosine max(0, N.L) averaged over normals spread
// about N with variance s2 (the same kernel, concentration (1 + s2) / s2): |N| times
// N.L where the light is well above every normal, light past the mean's
// terminator where some normals still face it. A size x layers RGBA table
// (R = G = B, A = 0) over N.L from -1 (columns) and the layers' variances (rows).
struct DiffuseSpreadTable {
  int size = 0, layers = 0;
  std::vector<float> rgba;
};
DiffuseSpreadTable tabulateDiffuseSpread(int size = 256, int layers = kLobeTableLayers);

// How much faster than the normal a lobe's axis turns, squared, for the
// environment's prefiltered lobes (which widen by exponent, not by table):
// the base C_xy (u.v - u_z v_z) + C_z u_z v_z is u.(a v + b R(v)) with
// a = (C_xy + C_z) / 2, b = (C_z - C_xy) / 2, so a tilt d of the normal
// turns the lobe's axis by about 2 b d / (|a| + |b|): 4 for a mirror lobe,
// about 0 for a lobe of u.v alone. The exponent n becomes n / (1 + spread n s2).
float lobeSpread(float cxy, float cz);

}  // namespace skg
