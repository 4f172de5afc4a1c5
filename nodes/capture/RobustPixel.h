#pragma once
// The robust photometric-stereo fit of one pixel for directional lights,
// allocation-free: the inner loop of solveRobust() for the common case (a
// capture rig of up to 12 lights), where the inverse normal matrix of every
// subset of lights is tabulated once, so re-fitting a pixel on a new inlier
// set is a table lookup and a 3x3 product.

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace skg {

struct RobustOptions;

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

class RobustPixelSolver {
public:
  RobustPixelSolver(const std::vector<glm::vec3>& unitLights, const RobustOptions& options);
  int lightCount() const { return n_; }
  // I: the pixel's n samples. Returns false when too few samples remain.
  bool solve(const float* I, float g[3], float* rms) const;

private:
  bool fit(std::uint32_t subset, const float* I, float g[3]) const;
  int n_;
  std::vector<glm::vec3> L_, H_;  // light and half-vector directions
  SubsetInverses inverses_;
  float darkFraction_, brightFraction_, shadowCos_, outlierScale_, highlightCos_, saturation_;
  int iterations_, minSamples_;
};

}  // namespace skg
