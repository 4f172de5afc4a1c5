#include "RobustPixel.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include "PhotometricStereo.h"

namespace skg {

SubsetInverses::SubsetInverses(const std::vector<glm::vec3>& L)
    : inv_(9u << L.size()), ok_(std::size_t(1) << L.size(), 0) {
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
    const double c00 = a11 * a22 - a12 * a12, c01 = a02 * a12 - a01 * a22, c02 = a01 * a12 - a02 * a11;
    const double det = a00 * c00 + a01 * c01 + a02 * c02;
    const double tr = a00 + a11 + a22;
    if (!(std::abs(det) > 1e-6 * tr * tr * tr)) continue;
    const double c11 = a00 * a22 - a02 * a02, c12 = a01 * a02 - a00 * a12, c22 = a00 * a11 - a01 * a01;
    const double k = 1.0 / det;
    float* m = &inv_[9 * s];
    const double v[9] = {c00, c01, c02, c01, c11, c12, c02, c12, c22};
    for (int i = 0; i < 9; ++i) m[i] = static_cast<float>(v[i] * k);
    ok_[s] = 1;
  }
}

RobustPixelSolver::RobustPixelSolver(const std::vector<glm::vec3>& L, const RobustOptions& o)
    : n_(static_cast<int>(L.size())), L_(L), inverses_(L), darkFraction_(float(o.initialDarkFraction)),
      brightFraction_(float(o.initialBrightFraction)), shadowCos_(float(o.shadowCosine)), outlierScale_(float(o.outlierScale)),
      highlightCos_(o.highlightHalfAngleDeg > 0 ? float(std::cos(o.highlightHalfAngleDeg * 3.14159265358979 / 180.0)) : 2.0f),
      saturation_(float(o.saturation)), iterations_(o.iterations), minSamples_(std::max(3, o.minSamples)) {
  for (const glm::vec3& l : L_) H_.push_back(glm::normalize(l + glm::vec3(0, 0, 1)));
}

bool RobustPixelSolver::fit(std::uint32_t subset, const float* I, float g[3]) const {
  const float* m = inverses_.inverse(subset);
  if (!m) return false;
  float b0 = 0, b1 = 0, b2 = 0;
  for (int i = 0; i < n_; ++i) {
    if (!(subset & (1u << i))) continue;
    b0 += L_[i].x * I[i];
    b1 += L_[i].y * I[i];
    b2 += L_[i].z * I[i];
  }
  g[0] = m[0] * b0 + m[1] * b1 + m[2] * b2;
  g[1] = m[3] * b0 + m[4] * b1 + m[5] * b2;
  g[2] = m[6] * b0 + m[7] * b1 + m[8] * b2;
  return true;
}

bool RobustPixelSolver::solve(const float* I, float g[3], float* rms) const {
  const int n = n_;
  // Saturated samples carry no information.
  std::uint32_t valid = 0;
  int order[SubsetInverses::kMaxLights];
  int m = 0;
  for (int i = 0; i < n; ++i) {
    if (!(I[i] < saturation_)) continue;
    valid |= 1u << i;
    // Insertion sort by intensity (n <= 12).
    int k = m++;
    while (k > 0 && I[order[k - 1]] > I[i]) {
      order[k] = order[k - 1];
      --k;
    }
    order[k] = i;
  }
  // Trimmed start: leave out the darkest and brightest valid samples.
  const int dark = static_cast<int>(darkFraction_ * m), bright = static_cast<int>(brightFraction_ * m);
  std::uint32_t use = 0;
  for (int k = dark; k < m - bright; ++k) use |= 1u << order[k];
  if (m - bright - dark < minSamples_ || !inverses_.inverse(use)) use = valid;
  if (!fit(use, I, g)) return false;
  float resid[SubsetInverses::kMaxLights], absr[SubsetInverses::kMaxLights];
  for (int it = 0; it < iterations_; ++it) {
    const float len = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    if (!(len > 1e-12f)) return false;
    const float inv = 1.0f / len;
    const float nx = g[0] * inv, ny = g[1] * inv, nz = g[2] * inv;
    std::uint32_t usable = 0;
    int count = 0;
    for (int i = 0; i < n; ++i) {
      const float shade = nx * L_[i].x + ny * L_[i].y + nz * L_[i].z;
      resid[i] = I[i] - len * std::max(0.0f, shade);
      const float spec = nx * H_[i].x + ny * H_[i].y + nz * H_[i].z;
      if ((valid & (1u << i)) && shade > shadowCos_ && spec <= highlightCos_) {
        usable |= 1u << i;
        absr[count++] = std::abs(resid[i]);
      }
    }
    if (count < minSamples_) return false;
    // Median by insertion sort: count <= 12, faster than nth_element here.
    for (int a = 1; a < count; ++a) {
      const float v = absr[a];
      int b = a;
      while (b > 0 && absr[b - 1] > v) {
        absr[b] = absr[b - 1];
        --b;
      }
      absr[b] = v;
    }
    // Robust scale: MAD of the usable samples, floored at 1 % of the albedo so
    // clean pixels keep all their samples.
    const float sigma = std::max(1.4826f * absr[count / 2], 0.01f * len);
    std::uint32_t next = 0;
    int kept = 0;
    const float limit = outlierScale_ * sigma;
    for (int i = 0; i < n; ++i)
      if ((usable & (1u << i)) && std::abs(resid[i]) <= limit) {
        next |= 1u << i;
        ++kept;
      }
    if (kept < minSamples_) return false;
    if (next == use) break;
    if (!inverses_.inverse(next)) return false;
    use = next;
    fit(use, I, g);
  }
  if (rms) {
    float e = 0;
    int used = 0;
    for (int i = 0; i < n; ++i) {
      if (!(use & (1u << i))) continue;
      const float r = I[i] - (g[0] * L_[i].x + g[1] * L_[i].y + g[2] * L_[i].z);
      e += r * r;
      ++used;
    }
    *rms = std::sqrt(e / float(used));
  }
  return true;
}

}  // namespace skg
