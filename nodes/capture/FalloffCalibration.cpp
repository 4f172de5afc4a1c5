#include "FalloffCalibration.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "PhotometricStereo.h"
#include "RobustPixel.h"
#include "nodes/common/Parallel.h"

namespace skg {
namespace {

constexpr double kStep = 0.05;
constexpr int kMinPixels = 32;
constexpr int kHoldOutsPerPixel = 8;  // evenly spread over the pixel's usable samples

// The samples to hold out: up to kHoldOutsPerPixel of those lit and
// unsaturated under the full fit g, evenly spread. Those on the specular peak
// stay in: the median ignores their large errors, and the solver's own
// highlight test decides whether the re-fit uses them.
int holdOuts(const RobustOptions& o, int n, const glm::vec3* L, const float* I, const float g[3], int* chosen) {
  const float len = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  if (!(len > 1e-12f)) return 0;
  int usable[64], count = 0;
  for (int i = 0; i < n && count < 64; ++i) {
    const float shade = (g[0] * L[i].x + g[1] * L[i].y + g[2] * L[i].z) / (len * std::max(1e-12f, glm::length(L[i])));
    if (I[i] < o.saturation && shade > o.shadowCosine) usable[count++] = i;
  }
  if (count <= o.minSamples) return 0;
  const int k = std::min(kHoldOutsPerPixel, count);
  for (int j = 0; j < k; ++j) chosen[j] = usable[j * count / k];
  return k;
}

// The held-out sample j's relative prediction error under the re-fit h.
void predict(const DiffuseFalloff& falloff, const RobustOptions& o, const glm::vec3& Lj, float Ij, const float h[3], std::vector<float>& out) {
  const float rho = std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
  const float ll = std::max(1e-12f, glm::length(Lj));
  if (!(rho > 1e-6f)) return;
  const float shade = (h[0] * Lj.x + h[1] * Lj.y + h[2] * Lj.z) / (rho * ll);
  if (shade > float(o.shadowCosine)) out.push_back(std::abs(Ij - rho * ll * falloff.shade(shade)) / rho);
}

// Any rig: one re-fit per held-out sample.
void holdOutErrors(const GeneralPixelSolver& solver, const DiffuseFalloff& falloff, const RobustOptions& o, int n, const glm::vec3* L,
                   const float* I, GeneralPixelSolver::Scratch& scratch, std::vector<float>& work, std::vector<float>& out) {
  float g[3];
  int chosen[kHoldOutsPerPixel];
  if (!solver.solve(n, L, I, scratch, g, nullptr)) return;
  const int count = holdOuts(o, n, L, I, g, chosen);
  work.assign(I, I + n);
  for (int k = 0; k < count; ++k) {
    const int j = chosen[k];
    work[j] = 2.0f;  // above saturation: the solver leaves it out
    float h[3];
    if (solver.solve(n, L, work.data(), scratch, h, nullptr)) predict(falloff, o, L[j], I[j], h, out);
    work[j] = I[j];
  }
}

// Up to 12 directional lights: the full fits of up to kLanes pixels are one
// batch, and each pixel's re-fits another (one held-out sample per lane).
void holdOutErrors(const RobustPixelSolver& solver, const DiffuseFalloff& falloff, const RobustOptions& o, int n, const glm::vec3* L,
                   const float* I, int pixels, std::vector<float>* out) {
  constexpr int W = RobustPixelSolver::kLanes;
  static_assert(kHoldOutsPerPixel <= W);
  float lanes[SubsetInverses::kMaxLights * W] = {}, g[3 * W], h[3 * W];
  PixelFit fits[W];
  bool solved[W], ok[W];
  for (int p = 0; p < pixels; ++p)
    for (int i = 0; i < n; ++i) lanes[i * W + p] = I[std::size_t(p) * n + i];
  solver.solveLanes(lanes, pixels, g, fits, solved);
  for (int p = 0; p < pixels; ++p) {
    if (!solved[p]) continue;
    const float* Ip = I + std::size_t(p) * n;
    int chosen[kHoldOutsPerPixel];
    const int count = holdOuts(o, n, L, Ip, g + 3 * p, chosen);
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < W; ++k) lanes[i * W + k] = Ip[i];
    for (int k = 0; k < count; ++k) lanes[chosen[k] * W + k] = 2.0f;  // above saturation: left out
    solver.solveLanes(lanes, count, h, fits, ok);
    for (int k = 0; k < count; ++k)
      if (ok[k]) predict(falloff, o, L[chosen[k]], Ip[chosen[k]], h + 3 * k, out[p]);
  }
}

double medianPredictionError(const CalibrationSamples& s, const RobustOptions& o, double gamma) {
  const DiffuseFalloff falloff{float(gamma)};
  const int pixels = s.pixels(), n = s.lights;
  const bool fast = !s.directional.empty();
  const GeneralPixelSolver general{o, float(gamma)};
  const std::unique_ptr<RobustPixelSolver> directional = fast ? std::make_unique<RobustPixelSolver>(s.directional, o, float(gamma)) : nullptr;
  std::vector<std::vector<float>> perPixel(pixels);
  constexpr int W = RobustPixelSolver::kLanes;
  const int batches = fast ? (pixels + W - 1) / W : pixels;
  skg::parallelFor(cv::Range(0, batches), [&](const cv::Range& r) {
    GeneralPixelSolver::Scratch scratch;
    std::vector<float> work;
    for (int b = r.start; b < r.end; ++b) {
      if (fast) {
        const int first = b * W, count = std::min(W, pixels - first);
        holdOutErrors(*directional, falloff, o, n, s.directional.data(), &s.I[std::size_t(first) * n], count, &perPixel[first]);
      } else {
        holdOutErrors(general, falloff, o, n, &s.L[std::size_t(b) * n], &s.I[std::size_t(b) * n], scratch, work, perPixel[b]);
      }
    }
  });
  std::vector<float> all;
  for (const auto& v : perPixel) all.insert(all.end(), v.begin(), v.end());
  if (all.empty()) return HUGE_VAL;
  std::nth_element(all.begin(), all.begin() + all.size() / 2, all.end());
  return all[all.size() / 2];
}

}  // namespace

FalloffCalibration calibrateFalloffExponent(const CalibrationSamples& s, const RobustOptions& o) {
  FalloffCalibration c;
  if (s.pixels() < kMinPixels || s.lights < 4) return c;
  for (double g = 1.0; g <= o.maxFalloffExponent + 1e-9; g += kStep) {
    c.candidates.push_back(g);
    c.error.push_back(medianPredictionError(s, o, g));
  }
  const int best = static_cast<int>(std::min_element(c.error.begin(), c.error.end()) - c.error.begin());
  c.exponent = c.candidates[best];
  if (best > 0 && best + 1 < static_cast<int>(c.error.size())) {
    // Vertex of the parabola through the best and its neighbours, kept within them.
    const double a = c.error[best - 1], b = c.error[best], d = c.error[best + 1];
    const double curvature = a - 2 * b + d;
    if (curvature > 0) c.exponent += std::clamp(0.5 * (a - d) / curvature, -0.5, 0.5) * kStep;
  }
  return c;
}

}  // namespace skg
