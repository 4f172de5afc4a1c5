#pragma once
// Pre-integrated skin scattering (Penner & Borshukov, "Pre-Integrated Skin
// Shading", GPU Pro 2, 2011): the diffuse light a curved patch of skin sends
// back, tabulated over the cosine between its normal and the light and its
// curvature.
//
// Light entering skin leaves it again some millimetres away, spread by a
// radial diffusion profile R(d). On a sphere of radius r lit from one side,
// a point at angle θ from the light receives, besides its own cos θ, the
// light that entered its neighbours at θ + x, weighted by R at the chord
// between them, 2 r sin(x/2):
//
//   D(θ, r) = ∫ max(cos(θ + x), 0) R(2 r sin(x / 2)) dx / ∫ R(2 r sin(x / 2)) dx,  x ∈ [-π, π]
//
// On a flat patch (r → ∞) this is Lambert's max(cos θ, 0); on a tight curve
// it softens the terminator and carries light past it, red further than
// green and blue because skin's red scatters furthest. R is d'Eon and
// Luebke's fit of measured skin (GPU Gems 3, ch. 14): a sum of six Gaussians
// whose variances run from 0.0064 to 7.41 mm² with per-channel weights.
//
// The table is what a shader reads: x from N·L in [-1, 1], y from the
// curvature 1/r in [0, kMaxScatteringCurvature] per millimetre.

#include <vector>

#include <glm/glm.hpp>

namespace skg {

inline constexpr float kMaxScatteringCurvature = 1.0f;  // 1/mm: a 1 mm radius, tighter than any skin

// The skin diffusion profile R(d) per RGB channel at distance d (mm), each
// channel integrating to 1 over the plane.
glm::vec3 skinDiffusionProfile(float distanceMm);

// D(θ, r) per channel for cos θ = nDotL and curvature 1/r (per mm; 0 = flat).
glm::vec3 scatteredDiffuse(float nDotL, float curvaturePerMm);

struct ScatteringTable {
  int width = 0, height = 0;    // x: N·L from -1 to 1; y: curvature from 0 to kMaxScatteringCurvature
  std::vector<float> rgba;      // row-major, a = 1
  glm::vec3 at(int x, int y) const { return {rgba[4 * (y * width + x)], rgba[4 * (y * width + x) + 1], rgba[4 * (y * width + x) + 2]}; }
};
ScatteringTable tabulateScattering(int width = 128, int height = 64);

}  // namespace skg
