#pragma once
// Image-based lighting for the preview, prepared once per environment on the
// CPU so that every BRDF, camera or light edit stays a plain redraw.
//
// An environment is an equirectangular radiance map (linear RGB float, row 0
// at the top = straight up; the image's centre column looks along -z, what
// the default camera sees behind the head; x grows toward the image's right
// quarter). From it:
//
// - Diffuse: the irradiance E(n) = integral of L(u) max(n.u, 0) du, held as
//   the nine spherical-harmonic coefficients of Ramamoorthi & Hanrahan 2001
//   (the radiance's first nine, already multiplied by the clamped cosine's
//   A_0 = pi, A_1 = 2 pi / 3, A_2 = pi / 4). Their error is a few percent of
//   the irradiance for any environment (the cosine has almost no energy
//   above l = 2).
// - Specular: a cube map whose mip levels hold the radiance prefiltered with
//   normalised Phong lobes, exponent kLevelExponent0 / 4^level (the lobe's
//   angular width doubles from level to level as the texels do). The shader
//   reads each Lafortune lobe at the level of its exponent, so a BRDF edit
//   needs no new prefiltering.
// - The Lafortune lobes are split as in Karis 2013's "split sum": lobe i's
//   response is A_i(n.v) x P(d_i, n_i), with A_i its directional albedo
//   (the exact response to a white environment, tabulated over n.v, rebuilt
//   per BRDF in a few milliseconds) and P the prefiltered radiance around
//   the lobe's peak direction d_i. An isotropic lobe
//   [C_xy (u.v - u_z v_z) + C_z u_z v_z]^n peaks along
//   w = C_xy (v - v_z n) + C_z v_z n; a lobe whose peak is below the horizon
//   (skin's grazing forward-scattering lobe) is read at the horizon in
//   that direction. Under a constant environment this is exact; elsewhere it
//   is the usual approximation of real-time image-based lighting.

#include <array>
#include <vector>

#include <glm/glm.hpp>
#include <opencv2/core.hpp>

#include "Lafortune.h"

namespace skg {

inline constexpr float kLevelExponent0 = 1600.0f;  // level 0: about one texel of a 64-texel face

struct PrefilteredEnvironment {
  std::array<glm::vec3, 9> irradianceSH{};  // E(n) = sum_i irradianceSH[i] Y_i(n) (irradianceAt)
  // levels[l][face]: CV_32FC3, (faceSize >> l)^2, faces in GL order (+x, -x,
  // +y, -y, +z, -z), row j at the cube's t = (j + 0.5) / size: GL's layout, uploaded as is.
  std::vector<std::array<cv::Mat, 6>> levels;
  int faceSize() const { return levels.empty() ? 0 : levels[0][0].rows; }
};

// Direction of an equirectangular coordinate (u right, v down, both in [0, 1]) and back.
glm::vec3 equirectDirection(float u, float v);
glm::vec2 equirectCoordinate(const glm::vec3& direction);
// Direction of the cube texel coordinate (s, t) in [0, 1]^2 of face 0-5 (GL's face table).
glm::vec3 cubeDirection(int face, float s, float t);

// Validates the map (CV_32FC3, at least 8x4, at most 16384 wide, finite and
// non-negative; throws std::invalid_argument saying what is wrong) and prefilters it.
PrefilteredEnvironment prefilterEnvironment(const cv::Mat& equirect, int faceSize = 64);

// The nine irradiance coefficients of an equirectangular map (validated as by prefilterEnvironment).
std::array<glm::vec3, 9> irradianceSHOf(const cv::Mat& equirect);
// The SH irradiance at unit n (the shader's irradianceSH).
glm::vec3 irradianceAt(const std::array<glm::vec3, 9>& sh, const glm::vec3& n);
// The mip level (fractional) that holds the prefilter for a Phong exponent.
float levelForExponent(float exponent, int levelCount);
// Trilinear read of the prefiltered cube along a direction (as the GPU's seamless cube sampler, up to edge blending).
glm::vec3 samplePrefiltered(const PrefilteredEnvironment& env, const glm::vec3& direction, float level);

// Each lobe's directional albedo A_i(c) = integral over the hemisphere of
// lobe_i(u, v) u_z du for a viewer at n.v = c, per channel: `size` samples
// of c from 0 to 1 (texel centres on the ends), RGBA with A = 0.
//
// With `layers` > 1 (specular anti-aliasing), layer l holds the lobe as seen
// through normals spread about n as a von Mises-Fisher of the variance
// NormalVariance.h decodes from l / (layers - 1), as a minified normal map's
// texel holds them: the albedo averaged over the spread, E[A_i(max(n'.v, 0))],
// and the direction the lobe is read along averaged over it with the
// albedo's weight (green channel), in the plane of n and v: a along v's part
// across n, b along n, and how much the directions' spread widens the read,
// as a cube-level offset 0.5 log2(1 + m (1 - R)) (R their mean length, m the
// lobe's mean exponent: a von Mises-Fisher of concentration 1 / (1 - R)
// convolved with the lobe). Layer 0 is the lobe at n itself (offset 0).
// A lobe without a mirror direction (skin's forward-scattering lobe 0) is
// read along each normal's own horizon, which turns with the normal: at the
// mean normal alone it reads one direction where its bumps read a wide band.
// Rows: lobe i's albedo layer l is row i * layers + l, its direction
// (3 + i) * layers + l.
struct LobeAlbedoTable {
  int size = 0, layers = 1;
  std::vector<float> rgba;  // rows() rows of size texels
  // Albedo and direction rows, for each lobe and layer.
  static constexpr int rowsFor(int layers) { return 6 * layers; }
  int rows() const { return rowsFor(layers); }
  // Linear between samples and between layers; `spread` is the encoded variance in [0, 1].
  glm::vec3 at(int lobe, float cosView, float spread = 0.0f) const;
  glm::vec3 direction(int lobe, float cosView, float spread = 0.0f) const;  // (a, b, level offset)
};
LobeAlbedoTable tabulateLobeAlbedo(const LafortuneBrdf& brdf, int size = 32, int layers = 1);
// The direction lobe i is read along (the peak, lifted to the horizon when below it), from the green channel's C.
glm::vec3 lobeLookupDirection(const LafortuneLobe& lobe, const glm::vec3& toViewer, const glm::vec3& normal);

// The CPU reference of the shader's environment term (before exposure):
// albedo / pi x diffuseScale x E(n) + sum_i A_i(n.v) P(d_i, n_i), all in the
// environment's frame (rotate n and v first).
glm::vec3 environmentRadiance(const PrefilteredEnvironment& env, const LobeAlbedoTable& albedoTable, const LafortuneBrdf& brdf,
                              const glm::vec3& albedo, float diffuseScale, const glm::vec3& toViewer, const glm::vec3& normal);

}  // namespace skg
