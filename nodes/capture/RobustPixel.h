#pragma once
// The robust photometric-stereo fit of one pixel, allocation-free.
//
// Reflectance model: I_i = rho * max(0, n . l_i)^gamma. gamma = 1 is
// Lambert's law; real diffuse surfaces (plaster, paint, glazed ceramic, skin
// and its silicone casts) fall off faster towards grazing light, because
// less light is transmitted into the material at grazing incidence (the
// Fresnel transmission term of Wolff's dielectric model) and because the
// surface's roughness shadows itself. A single exponent per capture models
// that: measured on DiLiGenT it is 1.09-1.40, and fitting it halves the
// error of a Lambertian fit on the ball (docs/capture.md).
//
// A pixel is solved by a trimmed start (the darkest and brightest samples
// left out of a first least-squares fit), then rounds of: classify every
// sample against the current fit (saturated, attached shadow, specular peak,
// outlier by its residual against a MAD scale) and re-solve on the inliers.
// With gamma != 1 the classification uses the gamma model and the re-solve
// is linear on the samples' Lambertian equivalents I_i (n . l_i)^(1 - gamma)
// under the current normal, a fixed point that runs at least two rounds.
// For a rig of up to 12 directional lights the inverse normal matrix of
// every subset of lights is tabulated once, so each re-fit is a table lookup
// and a 3x3 product (RobustPixelSolver); any other rig (more lights, point
// lights with per-pixel directions) goes through GeneralPixelSolver.

#include <algorithm>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace skg {

struct RobustOptions;

// Solves the 3x3 symmetric system A g = b, A given as its upper entries
// (a00, a01, a02, a11, a12, a22); false when A is (nearly) singular.
bool solveSymmetric3x3(const double a[6], const double b[3], double g[3]);

// Least squares g = argmin sum over the samples with use[i] of (I_i - L_i . g)^2,
// with the RMS residual when asked; false with fewer than 3 samples or a
// singular system.
bool fitNormalEquations(int n, const glm::vec3* L, const float* I, const unsigned char* use, double g[3], double* rms);

// s^gamma and s^(1 - gamma) for cosines s in [0, 1], tabulated (2,048
// intervals, linear interpolation: relative error below 1e-4 above the
// shadow cosine) so the fit costs no pow() per sample. The tables are
// built once per solve.
class DiffuseFalloff {
public:
  explicit DiffuseFalloff(float gamma);
  float gamma() const { return gamma_; }
  bool lambertian() const { return gamma_ == 1.0f; }
  // s^gamma, 0 for s <= 0 (and for NaN).
  float shade(float s) const {
    const float c = s > 0.0f ? std::min(s, 1.0f) : 0.0f;
    return lambertian() ? c : lookup(shade_, c);
  }
  // s^(1 - gamma), s clamped to [kMinCorrectedCosine, 1]: below that the
  // Lambertian equivalent of a sample would amplify its noise without bound
  // (samples that dark are attached shadows and never used anyway).
  float correction(float s) const { return lookup(correction_, s > kMinCorrectedCosine ? std::min(s, 1.0f) : kMinCorrectedCosine); }
  static constexpr float kMinCorrectedCosine = 1.0f / 64.0f;

private:
  static constexpr int kSize = 2048;
  // c in [0, 1].
  static float lookup(const std::vector<float>& t, float c) {
    const float x = c * float(kSize);
    const int i = std::min(int(x), kSize - 1);
    return t[i] + (x - float(i)) * (t[i + 1] - t[i]);
  }
  float gamma_;
  std::vector<float> shade_, correction_;
};

class SubsetInverses {
public:
  static constexpr int kMaxLights = 12;
  explicit SubsetInverses(const std::vector<glm::vec3>& unitLights);
  // (L_S^T L_S)^-1 as 9 floats for the subset S (bit i = light i), or nullptr
  // when S has fewer than 3 lights or they cannot determine a normal.
  const float* inverse(std::uint32_t subset) const { return ok_[subset] ? &inv_[9 * subset] : nullptr; }

private:
  std::vector<float> inv_;
  std::vector<unsigned char> ok_;
};

// RobustOptions as both solvers apply them to a pixel's samples.
struct SampleRules {
  explicit SampleRules(const RobustOptions& options);
  double darkFraction, brightFraction;  // of the valid samples, left out of the trimmed start
  double shadowCosine, highlightCosine;  // attached shadow below, specular peak above (2: no peak test)
  double outlierScale, saturation;
  int iterations, refineIterations, minSamples;
};

// What a pixel's fit reports besides g = rho n.
struct PixelFit {
  float rms = 0.0f;  // RMS residual of the model over the samples used
  int used = 0;      // how many samples the final fit used
};

class RobustPixelSolver {
public:
  // Pixels solved together: the classification's arithmetic runs across
  // them in vectorisable loops (the per-pixel version spent its time in
  // branches and a sort).
  static constexpr int kLanes = 8;
  RobustPixelSolver(const std::vector<glm::vec3>& unitLights, const RobustOptions& options, float gamma);
  int lightCount() const { return n_; }
  // I: the pixel's n samples. Returns false when too few samples remain.
  bool solve(const float* I, float g[3], PixelFit* fit = nullptr) const;
  // `count` <= kLanes pixels at once: I[i * kLanes + k] is light i's sample of
  // pixel k (lanes past `count` are read but ignored: keep them initialised);
  // g[3 k ..] receives pixel k's rho n, ok[k] whether it was solved. The same
  // result as solve() pixel by pixel.
  void solveLanes(const float* I, int count, float* g, PixelFit* fit, bool* ok) const;

private:
  bool startLane(const float* I, int k, std::uint32_t& valid, std::uint32_t& use, float g[3]) const;
  bool fitLane(std::uint32_t subset, const float* I, int k, float g[3]) const;
  void polishLane(std::uint32_t use, const float* I, int k, float g[3]) const;
  void classifyLanes(const float* I, int count, const float* g, const std::uint32_t* valid, bool lambertian, float* correction,
                     std::uint32_t* inliers, int* kept) const;
  int n_;
  // Light and half-vector directions, by component.
  float lx_[SubsetInverses::kMaxLights] = {}, ly_[SubsetInverses::kMaxLights] = {}, lz_[SubsetInverses::kMaxLights] = {};
  float hx_[SubsetInverses::kMaxLights] = {}, hy_[SubsetInverses::kMaxLights] = {}, hz_[SubsetInverses::kMaxLights] = {};
  SubsetInverses inverses_;
  DiffuseFalloff falloff_;
  SampleRules rules_;
};

// The same fit for any number of lights, each sample with its own direction
// (point lights: per-pixel directions, the fall-off with distance folded into
// the vector's length). Scratch space is the caller's, one per thread.
class GeneralPixelSolver {
public:
  struct Scratch {
    std::vector<unsigned char> valid, use, next;
    std::vector<int> order;
    std::vector<float> resid, inliers, corrected;
  };
  GeneralPixelSolver(const RobustOptions& options, float gamma);
  bool solve(int n, const glm::vec3* L, const float* I, Scratch& s, float g[3], PixelFit* fit = nullptr) const;

private:
  int classify(int n, const glm::vec3* L, const float* I, const float g[3], bool lambertian, Scratch& s) const;
  bool refitCorrected(int n, const glm::vec3* L, const float* I, const std::vector<unsigned char>& use, Scratch& s, float g[3]) const;
  DiffuseFalloff falloff_;
  SampleRules rules_;
};

}  // namespace skg
