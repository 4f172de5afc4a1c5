#include "RobustPixel.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numeric>

#include "PhotometricStereo.h"

namespace skg {

namespace {

// The cofactors and determinant of a symmetric 3x3 matrix given as its upper
// entries, or false when it is singular relative to its trace cubed.
struct Cofactors3x3 {
  double c00, c01, c02, c11, c12, c22, det;
};
bool cofactors(double a00, double a01, double a02, double a11, double a12, double a22, double relativeTolerance, Cofactors3x3& c) {
  c.c00 = a11 * a22 - a12 * a12;
  c.c01 = a02 * a12 - a01 * a22;
  c.c02 = a01 * a12 - a02 * a11;
  c.det = a00 * c.c00 + a01 * c.c01 + a02 * c.c02;
  const double trace = a00 + a11 + a22;
  if (!(std::abs(c.det) > relativeTolerance * trace * trace * trace)) return false;
  c.c11 = a00 * a22 - a02 * a02;
  c.c12 = a01 * a02 - a00 * a12;
  c.c22 = a00 * a11 - a01 * a01;
  return true;
}

}  // namespace

bool solveSymmetric3x3(const double a[6], const double b[3], double g[3]) {
  Cofactors3x3 c;
  if (!cofactors(a[0], a[1], a[2], a[3], a[4], a[5], 1e-9, c)) return false;
  const double inv = 1.0 / c.det;
  g[0] = (c.c00 * b[0] + c.c01 * b[1] + c.c02 * b[2]) * inv;
  g[1] = (c.c01 * b[0] + c.c11 * b[1] + c.c12 * b[2]) * inv;
  g[2] = (c.c02 * b[0] + c.c12 * b[1] + c.c22 * b[2]) * inv;
  return true;
}

bool fitNormalEquations(int n, const glm::vec3* L, const float* I, const unsigned char* use, double g[3], double* rms) {
  double a[6] = {0, 0, 0, 0, 0, 0}, b[3] = {0, 0, 0}, ss = 0;
  int count = 0;
  for (int i = 0; i < n; ++i) {
    if (!use[i]) continue;
    const glm::dvec3 l(L[i]);
    const double v = I[i];
    a[0] += l.x * l.x;
    a[1] += l.x * l.y;
    a[2] += l.x * l.z;
    a[3] += l.y * l.y;
    a[4] += l.y * l.z;
    a[5] += l.z * l.z;
    b[0] += l.x * v;
    b[1] += l.y * v;
    b[2] += l.z * v;
    ss += v * v;
    ++count;
  }
  if (count < 3 || !solveSymmetric3x3(a, b, g)) return false;
  if (rms) *rms = std::sqrt(std::max(0.0, ss - (b[0] * g[0] + b[1] * g[1] + b[2] * g[2])) / count);
  return true;
}

namespace {

// Robust scale of the residuals: their MAD, floored at 1 % of the albedo so
// clean pixels keep all their samples.
float robustScale(float medianAbsResidual, float albedo) { return std::max(1.4826f * medianAbsResidual, 0.01f * albedo); }

float highlightCosine(double degrees) { return degrees > 0 ? float(std::cos(degrees * 3.14159265358979 / 180.0)) : 2.0f; }

// Fixed-point steps after the last classification, on its inlier set.
constexpr int kPolishSteps = 1;

}  // namespace

SampleRules::SampleRules(const RobustOptions& o)
    : darkFraction(o.initialDarkFraction), brightFraction(o.initialBrightFraction), shadowCosine(o.shadowCosine),
      highlightCosine(skg::highlightCosine(o.highlightHalfAngleDeg)), outlierScale(o.outlierScale), saturation(o.saturation),
      iterations(o.iterations), refineIterations(o.refineIterations), minSamples(std::max(3, o.minSamples)) {}

DiffuseFalloff::DiffuseFalloff(float gamma) : gamma_(gamma), shade_(kSize + 1), correction_(kSize + 1) {
  for (int k = 0; k <= kSize; ++k) {
    const double s = double(k) / kSize;
    shade_[k] = float(std::pow(s, double(gamma)));
    correction_[k] = float(std::pow(std::max(s, double(kMinCorrectedCosine)), 1.0 - double(gamma)));
  }
}

SubsetInverses::SubsetInverses(const std::vector<glm::vec3>& L) : inv_(9u << L.size()), ok_(std::size_t(1) << L.size(), 0) {
  const std::uint32_t count = 1u << L.size();
  for (std::uint32_t s = 0; s < count; ++s) {
    if (std::popcount(s) < 3) continue;
    double a00 = 0, a01 = 0, a02 = 0, a11 = 0, a12 = 0, a22 = 0;
    for (std::size_t i = 0; i < L.size(); ++i) {
      if (!(s & (1u << i))) continue;
      const glm::dvec3 l(L[i]);
      a00 += l.x * l.x;
      a01 += l.x * l.y;
      a02 += l.x * l.z;
      a11 += l.y * l.y;
      a12 += l.y * l.z;
      a22 += l.z * l.z;
    }
    Cofactors3x3 c;
    if (!cofactors(a00, a01, a02, a11, a12, a22, 1e-6, c)) continue;
    const double k = 1.0 / c.det;
    float* m = &inv_[9 * s];
    const double v[9] = {c.c00, c.c01, c.c02, c.c01, c.c11, c.c12, c.c02, c.c12, c.c22};
    for (int i = 0; i < 9; ++i) m[i] = static_cast<float>(v[i] * k);
    ok_[s] = 1;
  }
}

// --- up to 12 directional lights ------------------------------------------

RobustPixelSolver::RobustPixelSolver(const std::vector<glm::vec3>& L, const RobustOptions& o, float gamma)
    : n_(static_cast<int>(L.size())), inverses_(L), falloff_(gamma), rules_(o) {
  for (int i = 0; i < n_; ++i) {
    const glm::vec3 h = glm::normalize(L[i] + glm::vec3(0, 0, 1));
    lx_[i] = L[i].x;
    ly_[i] = L[i].y;
    lz_[i] = L[i].z;
    hx_[i] = h.x;
    hy_[i] = h.y;
    hz_[i] = h.z;
  }
}

bool RobustPixelSolver::solve(const float* I, float g[3], PixelFit* fit) const {
  float lanes[SubsetInverses::kMaxLights * kLanes] = {};
  for (int i = 0; i < n_; ++i) lanes[i * kLanes] = I[i];
  float out[3 * kLanes];
  PixelFit fits[kLanes];
  bool ok[kLanes];
  solveLanes(lanes, 1, out, fits, ok);
  std::copy(out, out + 3, g);
  if (fit) *fit = fits[0];
  return ok[0];
}

// Trimmed start of lane k: the darkest and brightest valid samples left out.
bool RobustPixelSolver::startLane(const float* I, int k, std::uint32_t& valid, std::uint32_t& use, float g[3]) const {
  int order[SubsetInverses::kMaxLights];
  int m = 0;
  valid = 0;
  const float saturation = float(rules_.saturation);
  for (int i = 0; i < n_; ++i) {
    const float v = I[i * kLanes + k];
    if (!(v < saturation)) continue;  // saturated samples carry no information
    valid |= 1u << i;
    int j = m++;  // insertion sort by intensity (n <= 12)
    while (j > 0 && I[order[j - 1] * kLanes + k] > v) {
      order[j] = order[j - 1];
      --j;
    }
    order[j] = i;
  }
  const int dark = static_cast<int>(float(rules_.darkFraction) * m), bright = static_cast<int>(float(rules_.brightFraction) * m);
  use = 0;
  for (int j = dark; j < m - bright; ++j) use |= 1u << order[j];
  if (m - bright - dark < rules_.minSamples || !inverses_.inverse(use)) use = valid;
  return fitLane(use, I, k, g);
}

bool RobustPixelSolver::fitLane(std::uint32_t subset, const float* I, int k, float g[3]) const {
  const float* m = inverses_.inverse(subset);
  if (!m) return false;
  float b0 = 0, b1 = 0, b2 = 0;
  for (int i = 0; i < n_; ++i) {
    if (!(subset & (1u << i))) continue;
    const float v = I[i * kLanes + k];
    b0 += lx_[i] * v;
    b1 += ly_[i] * v;
    b2 += lz_[i] * v;
  }
  g[0] = m[0] * b0 + m[1] * b1 + m[2] * b2;
  g[1] = m[3] * b0 + m[4] * b1 + m[5] * b2;
  g[2] = m[6] * b0 + m[7] * b1 + m[8] * b2;
  return true;
}

// One classification of every lane against its fit, written so the loops
// over lanes vectorise: shading, residuals and the usable test per light,
// then the median absolute residual by a sorting network over the lights
// (odd-even transposition; unusable samples sort last as +inf), then the
// inlier bits. With gamma != 1, correction[i * kLanes + k] = (n.l)^(1 - gamma)
// is kept for the re-fit.
void RobustPixelSolver::classifyLanes(const float* I, int count, const float* g, const std::uint32_t* valid, bool lambertian,
                                      float* correction, std::uint32_t* inliers, int* kept) const {
  constexpr int W = kLanes;
  const int n = n_;
  const float shadowCos = float(rules_.shadowCosine), highlightCos = float(rules_.highlightCosine);
  float nx[W], ny[W], nz[W], len[W];
  for (int k = 0; k < W; ++k) {
    len[k] = std::sqrt(g[3 * k] * g[3 * k] + g[3 * k + 1] * g[3 * k + 1] + g[3 * k + 2] * g[3 * k + 2]);
    const float inv = len[k] > 1e-12f ? 1.0f / len[k] : 0.0f;
    nx[k] = g[3 * k] * inv;
    ny[k] = g[3 * k + 1] * inv;
    nz[k] = g[3 * k + 2] * inv;
  }
  float resid[SubsetInverses::kMaxLights * W], sorted[SubsetInverses::kMaxLights * W];
  std::uint32_t usable[SubsetInverses::kMaxLights * W];
  std::uint32_t usableCount[W] = {};
  for (int i = 0; i < n; ++i) {
    float s[W];
    const float* v = I + i * W;
    float* r = resid + i * W;
    float* a = sorted + i * W;
    for (int k = 0; k < W; ++k) s[k] = nx[k] * lx_[i] + ny[k] * ly_[i] + nz[k] * lz_[i];
    if (lambertian)
      for (int k = 0; k < W; ++k) r[k] = v[k] - len[k] * std::max(0.0f, s[k]);
    else {
      // One table read per sample serves both the model, s^gamma = s / s^(1 - gamma),
      // and the Lambertian equivalent I s^(1 - gamma) the re-fit uses.
      float* c = correction + i * W;
      for (int k = 0; k < W; ++k) c[k] = falloff_.correction(s[k]);
      for (int k = 0; k < W; ++k) r[k] = v[k] - len[k] * (s[k] > 0.0f ? s[k] / c[k] : 0.0f);
    }
    std::uint32_t* u = usable + i * W;
    for (int k = 0; k < W; ++k) {
      const float spec = nx[k] * hx_[i] + ny[k] * hy_[i] + nz[k] * hz_[i];
      u[k] = ((valid[k] >> i) & 1u) & std::uint32_t(s[k] > shadowCos) & std::uint32_t(spec <= highlightCos);
      a[k] = u[k] ? std::abs(r[k]) : HUGE_VALF;
      usableCount[k] += u[k];
    }
  }
  for (int round = 0; round < n; ++round)
    for (int i = round & 1; i + 1 < n; i += 2) {
      float* lo = sorted + i * W;
      float* hi = lo + W;
      for (int k = 0; k < W; ++k) {
        const float x = lo[k], y = hi[k];
        lo[k] = std::min(x, y);
        hi[k] = std::max(x, y);
      }
    }
  // The outlier limit per lane (infinite where too few samples are usable:
  // the lane then keeps nothing), then the inlier bits, vectorised over lanes.
  float limit[W];
  for (int k = 0; k < W; ++k) {
    const int enough = int(usableCount[k]) >= rules_.minSamples && len[k] > 1e-12f;
    const float median = sorted[std::min<std::uint32_t>(usableCount[k] / 2, std::uint32_t(n - 1)) * W + k];
    limit[k] = enough ? float(rules_.outlierScale) * robustScale(median, len[k]) : -1.0f;
  }
  std::uint32_t bits[W] = {}, counts[W] = {};
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < W; ++k) {
      const std::uint32_t in = usable[i * W + k] & std::uint32_t(std::abs(resid[i * W + k]) <= limit[k]);
      bits[k] |= in << i;
      counts[k] += in;
    }
  for (int k = 0; k < count; ++k) {
    inliers[k] = bits[k];
    kept[k] = int(counts[k]);
  }
}

void RobustPixelSolver::polishLane(std::uint32_t use, const float* I, int k, float g[3]) const {
  float corrected[SubsetInverses::kMaxLights * kLanes];
  for (int step = 0; step < kPolishSteps; ++step) {
    const float len = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    for (int i = 0; i < n_; ++i)
      corrected[i * kLanes + k] = I[i * kLanes + k] * falloff_.correction((g[0] * lx_[i] + g[1] * ly_[i] + g[2] * lz_[i]) / len);
    float h[3];
    if (!fitLane(use, corrected, k, h) || !(h[0] * h[0] + h[1] * h[1] + h[2] * h[2] > 1e-24f)) return;
    std::copy(h, h + 3, g);
  }
}

void RobustPixelSolver::solveLanes(const float* I, int count, float* g, PixelFit* fit, bool* ok) const {
  constexpr int W = kLanes;
  const int n = n_;
  std::uint32_t valid[W], use[W], next[W];
  int kept[W];
  bool active[W];
  int activeCount = 0;
  for (int k = 0; k < W; ++k) {
    ok[k] = k < count && startLane(I, k, valid[k], use[k], g + 3 * k);
    active[k] = ok[k];
    activeCount += active[k];
    if (k >= count) {
      g[3 * k] = g[3 * k + 1] = g[3 * k + 2] = 0.0f;
      valid[k] = 0;
    }
  }
  // Alternate: classify every sample against the current fit, re-solve on
  // the inliers. With gamma != 1 the re-solve is on the samples' Lambertian
  // equivalents I (n.l)^(1 - gamma) under the current normal (a fixed
  // point), so it runs at least twice even when the inlier set settles at
  // once. A lane that has settled (or failed) keeps its fit while the others go on.
  const bool lambertian = falloff_.lambertian();
  const int rounds = lambertian ? rules_.iterations : rules_.refineIterations;
  const auto retire = [&](int k) {
    active[k] = false;
    --activeCount;
  };
  float corrected[SubsetInverses::kMaxLights * W];
  for (int it = 0; it < rounds && activeCount > 0; ++it) {
    classifyLanes(I, count, g, valid, lambertian, corrected, next, kept);
    if (!lambertian)  // every lane's Lambertian-equivalent samples under its current normal
      for (int j = 0; j < n * W; ++j) corrected[j] *= I[j];
    for (int k = 0; k < count; ++k) {
      if (!active[k]) continue;
      float* gk = g + 3 * k;
      if (kept[k] < rules_.minSamples || !inverses_.inverse(next[k])) {
        if (lambertian || it == 0) ok[k] = false;
        retire(k);
        continue;
      }
      const bool settled = next[k] == use[k];
      if (lambertian) {
        if (settled) {
          retire(k);
          continue;
        }
        use[k] = next[k];
        fitLane(use[k], I, k, gk);
        continue;
      }
      float h[3];
      fitLane(next[k], corrected, k, h);
      if (!(h[0] * h[0] + h[1] * h[1] + h[2] * h[2] > 1e-24f)) {  // collapsed: keep the last good fit
        retire(k);
        continue;
      }
      std::copy(h, h + 3, gk);
      use[k] = next[k];
      if (settled && it > 0) retire(k);
    }
  }
  // The fixed point converges slowly where the inlier set settles at once:
  // a few more steps on the final set, without re-classifying (cheap).
  if (!lambertian)
    for (int k = 0; k < count; ++k)
      if (ok[k]) polishLane(use[k], I, k, g + 3 * k);
  for (int k = 0; k < count; ++k) {
    if (!ok[k]) continue;
    const float* gk = g + 3 * k;
    const float len = std::sqrt(gk[0] * gk[0] + gk[1] * gk[1] + gk[2] * gk[2]);
    float e = 0;
    int used = 0;
    for (int i = 0; i < n; ++i) {
      if (!(use[k] & (1u << i))) continue;
      const float r = I[i * W + k] - len * falloff_.shade((gk[0] * lx_[i] + gk[1] * ly_[i] + gk[2] * lz_[i]) / len);
      e += r * r;
      ++used;
    }
    fit[k].rms = std::sqrt(e / float(std::max(used, 1)));
    fit[k].used = used;
  }
}

// --- any rig ------------------------------------------------------------

namespace {

bool fitSamples(int n, const glm::vec3* L, const float* I, const unsigned char* use, float g[3]) {
  double x[3];
  if (!fitNormalEquations(n, L, I, use, x, nullptr)) return false;
  for (int c = 0; c < 3; ++c) g[c] = float(x[c]);
  return true;
}

}  // namespace

GeneralPixelSolver::GeneralPixelSolver(const RobustOptions& o, float gamma) : falloff_(gamma), rules_(o) {}

// Writes the inliers against g into s.next; returns their count (0 when the fit collapsed).
int GeneralPixelSolver::classify(int n, const glm::vec3* L, const float* I, const float g[3], bool lambertian, Scratch& s) const {
  const double len = std::sqrt(double(g[0]) * g[0] + double(g[1]) * g[1] + double(g[2]) * g[2]);
  if (!(len > 1e-12)) return 0;
  const glm::dvec3 nrm(g[0] / len, g[1] / len, g[2] / len);
  s.resid.resize(n);
  s.next.resize(n);
  s.inliers.clear();
  for (int i = 0; i < n; ++i) {
    const glm::dvec3 l(L[i]);
    const double ll = std::max(1e-12, glm::length(l));
    const double shade = glm::dot(nrm, l) / ll;
    const double model = lambertian ? std::max(0.0, shade) : double(falloff_.shade(float(shade)));
    s.resid[i] = static_cast<float>(I[i] - len * ll * model);
    bool ok = s.valid[i] && shade > rules_.shadowCosine;
    if (ok && rules_.highlightCosine < 1.0) ok = glm::dot(nrm, glm::normalize(l / ll + glm::dvec3(0, 0, 1))) <= rules_.highlightCosine;
    s.next[i] = ok;
    if (ok) s.inliers.push_back(std::abs(s.resid[i]));
  }
  if (static_cast<int>(s.inliers.size()) < rules_.minSamples) return 0;
  std::nth_element(s.inliers.begin(), s.inliers.begin() + s.inliers.size() / 2, s.inliers.end());
  const double limit = rules_.outlierScale * robustScale(s.inliers[s.inliers.size() / 2], float(len));
  int count = 0;
  for (int i = 0; i < n; ++i) {
    s.next[i] = s.next[i] && std::abs(s.resid[i]) <= limit;
    count += s.next[i];
  }
  return count >= rules_.minSamples ? count : 0;
}

// One fixed-point step: the samples' Lambertian equivalents under g, solved
// on `use`. Leaves g alone and returns false when the fit fails.
bool GeneralPixelSolver::refitCorrected(int n, const glm::vec3* L, const float* I, const std::vector<unsigned char>& use, Scratch& s,
                                        float g[3]) const {
  const float len = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  s.corrected.resize(n);
  for (int i = 0; i < n; ++i) {
    const float ll = std::max(1e-12f, glm::length(L[i]));
    s.corrected[i] = I[i] * falloff_.correction((g[0] * L[i].x + g[1] * L[i].y + g[2] * L[i].z) / (len * ll));
  }
  float h[3];
  if (!fitSamples(n, L, s.corrected.data(), use.data(), h) || !(h[0] * h[0] + h[1] * h[1] + h[2] * h[2] > 1e-24f)) return false;
  std::copy(h, h + 3, g);
  return true;
}

bool GeneralPixelSolver::solve(int n, const glm::vec3* L, const float* I, Scratch& s, float g[3], PixelFit* fit) const {
  s.valid.resize(n);
  s.order.clear();
  for (int i = 0; i < n; ++i) {
    s.valid[i] = I[i] < rules_.saturation;
    if (s.valid[i]) s.order.push_back(i);
  }
  const int nValid = static_cast<int>(s.order.size());
  // Trimmed start: drop the darkest and brightest valid samples by rank.
  std::sort(s.order.begin(), s.order.end(), [&](int a, int b) { return I[a] < I[b]; });
  const int dark = static_cast<int>(rules_.darkFraction * nValid), bright = static_cast<int>(rules_.brightFraction * nValid);
  s.use.assign(n, 0);
  for (int k = dark; k < nValid - bright; ++k) s.use[s.order[k]] = 1;
  if (nValid - bright - dark < rules_.minSamples) s.use = s.valid;
  if (!fitSamples(n, L, I, s.use.data(), g)) return false;
  // The rounds of RobustPixelSolver::solveLanes, sample by sample.
  const bool lambertian = falloff_.lambertian();
  const int rounds = lambertian ? rules_.iterations : rules_.refineIterations;
  for (int it = 0; it < rounds; ++it) {
    if (!classify(n, L, I, g, lambertian, s)) {
      if (lambertian || it == 0) return false;
      break;  // keep the last good fit
    }
    const bool settled = s.next == s.use;
    if (lambertian) {
      if (settled) break;
      s.use = s.next;
      if (!fitSamples(n, L, I, s.use.data(), g)) return false;
      continue;
    }
    if (!refitCorrected(n, L, I, s.next, s, g)) break;
    s.use = s.next;
    if (settled && it > 0) break;
  }
  for (int step = 0; !lambertian && step < kPolishSteps; ++step)  // as RobustPixelSolver::polishLane
    if (!refitCorrected(n, L, I, s.use, s, g)) break;
  if (fit) {
    const float len = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    double e = 0;
    int used = 0;
    for (int i = 0; i < n; ++i) {
      if (!s.use[i]) continue;
      const float ll = std::max(1e-12f, glm::length(L[i]));
      const float shade = (g[0] * L[i].x + g[1] * L[i].y + g[2] * L[i].z) / (len * ll);
      const double r = I[i] - len * ll * falloff_.shade(shade);
      e += r * r;
      ++used;
    }
    fit->rms = float(std::sqrt(e / std::max(used, 1)));
    fit->used = used;
  }
  return true;
}

}  // namespace skg
