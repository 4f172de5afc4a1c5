#pragma once
// The lights' specular under specular anti-aliasing: the Lafortune lobes
// averaged over the spread of normals a minified texel covers (Toksvig's
// variance s2, NormalVariance.h), as the pixel shader computes it
// (PreviewShaders.h, TOKSVIG), and its CPU twin for tests.
//
// What a texel should show is E[f(u, v; n') max(0, n'.u)] over its normals
// n' spread about their mean N. One table fetch and one cosine approximate
// that expectation; three things make the approximation hold away from the
// mirror configuration and the front light (tests/preview/test_prefiltered_lobes.cpp
// measures each against Monte Carlo over bumps with Gaussian slopes):
//
// - A mirror lobe (LobeTable.h's lobeSpread about 4: skin's lobes 1 and 2)
//   moves with the normal, and the layered table convolves it over the
//   spread of mirror directions. A tilt across the plane of N and v turns
//   the mirror direction by only 2 N.v times the tilt, so the layers are
//   read at the variance whose isotropic kernel peaks as high as that
//   anisotropic spread (mirrorSpreadVariance).
// - The bumps that light a mirror lobe face the half vector H of u and v,
//   and their cosine with the light is theirs, not the mean normal's: 14
//   degrees off the mirror configuration in the plane of u and v, lit from
//   behind-side, skin's wide lobe came out 32 % too dark on the mean
//   normal's cosine (10 % with this one). The mirror lobes take the cosine of
//   the most likely lit normal instead: the mode of the product of the
//   spread (a von Mises-Fisher of concentration k = (1 + s2) / s2 about N)
//   and the lobe seen as a function of the normal (about H, precision
//   P = 4 b n / (a u.v + b) in the plane of u and v and P cos^2(beta) across
//   it, a and b as in lobeSpread, 2 beta the angle between u and v), each
//   axis a share P / (k + P) of the way from N to H. One P serves all mirror
//   lobes: the widest one's, whose tail away from the peak is what the
//   cosine changes (the sharp lobe's peak sits where N = H anyway).
// - A lobe of u.v alone (lobeSpread near 0: skin's forward-scattering lobe
//   0) does not move with the normal: no spread blurs it, and its cosine is
//   the spread's mean clamped cosine (LobeTable.h's DiffuseSpreadTable), as
//   the diffuse's. It is read from a plain (unlayered) table.
//
// The shader also counts the spread between the texels its filter blends
// (PreviewShaders.h), which the texels' alpha cannot hold.

#include <glm/glm.hpp>

#include "Lafortune.h"
#include "LobeTable.h"

namespace skg {

// A lobe whose axis turns with the normal at least as fast as the normal
// itself on some channel (lobeSpread >= 1).
bool isMirrorLobe(const LafortuneLobe& lobe);

// The BRDF's mirror lobes and its other lobes, each with the rest zeroed
// (a zero lobe adds nothing); rhoD stays with `other`.
struct SplitLobes {
  LafortuneBrdf mirror, other;
};
SplitLobes splitLobes(const LafortuneBrdf& brdf);

// The widest mirror lobe's green channel as u.(a v + b R(v)) to the power
// n (LobeTable.h, lobeSpread): the one whose precision about H the mirror
// cosine uses. n = 0 where the BRDF has no mirror lobe.
struct MirrorLobeShape {
  float a = 0.0f, b = 0.0f, n = 0.0f;
};
MirrorLobeShape widestMirrorLobe(const LafortuneBrdf& brdf);

// The variance at which the mirror lobes' layers are read: a tilt of the
// normal across the plane of n and v turns the mirror direction by only
// 2 n.v times the tilt (in the plane, by twice the tilt), and the isotropic
// spread whose kernel peaks as high as that anisotropic one has the
// geometric mean of the two variances: the spread's per-axis variance
// s2 / (1 + s2) (NormalVariance.h, spreadConcentration) times n.v.
float mirrorSpreadVariance(float variance, float cosNV);

// The cosine with the light u the mirror lobes take: at normalize(N + P s2 H),
// P = 4 b n / (a u.v + b) (0 where the lobe's peak is not positive).
float mirrorLobeCosine(const MirrorLobeShape& shape, const glm::vec3& u, const glm::vec3& v, const glm::vec3& n, float variance);

// The spread's mean clamped cosine, as the GPU's bilinear read of the table
// (columns N.u from -1, rows the layers' variances) gives it.
float lookUpDiffuseSpread(const DiffuseSpreadTable& table, float cosine, float variance);

// What the shader reads for the lights' specular with anti-aliasing that
// depends on the BRDF (rebuilt on an edit; the spread cosine's table does not).
struct PrefilteredLobeTables {
  LobeTable mirror;  // the mirror lobes, layered
  LobeTable other;   // the other lobes, one layer
  MirrorLobeShape shape;
};
PrefilteredLobeTables tabulatePrefilteredLobes(const LafortuneBrdf& brdf, int size = 256, int layers = kLobeTableLayers);

// The shader's specular for unit u (light), v (view) about the texel's mean
// normal direction n with spread `variance`: the lobes times their cosines,
// per channel (the light's irradiance excluded). 0 where the spread cosine
// (from `cosine`, tabulateDiffuseSpread's table) is 0.
glm::vec3 prefilteredSpecular(const PrefilteredLobeTables& tables, const DiffuseSpreadTable& cosine, const glm::vec3& u, const glm::vec3& v, const glm::vec3& n,
                              float variance);

}  // namespace skg
