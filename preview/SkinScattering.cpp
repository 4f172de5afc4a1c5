#include "SkinScattering.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <tbb/parallel_for.h>

namespace skg {

namespace {

constexpr float kPi = 3.14159265358979f;

struct Gaussian {
  float variance;  // mm²
  glm::vec3 weight;
};

// d'Eon & Luebke's six-Gaussian fit of skin's diffusion profile (GPU Gems 3, ch. 14, table 14-1).
constexpr std::array<Gaussian, 6> kSkin{{
    {0.0064f, {0.233f, 0.455f, 0.649f}},
    {0.0484f, {0.100f, 0.336f, 0.344f}},
    {0.187f, {0.118f, 0.198f, 0.0f}},
    {0.567f, {0.113f, 0.007f, 0.007f}},
    {1.99f, {0.358f, 0.004f, 0.0f}},
    {7.41f, {0.078f, 0.0f, 0.0f}},
}};

// The weights of each channel sum to 1 within rounding (1.000, 1.000, 1.000): normalised here exactly.
glm::vec3 weightSums() {
  glm::vec3 s(0.0f);
  for (const Gaussian& g : kSkin) s += g.weight;
  return s;
}

}  // namespace

glm::vec3 skinDiffusionProfile(float d) {
  static const glm::vec3 sums = weightSums();
  glm::vec3 r(0.0f);
  for (const Gaussian& g : kSkin) r += g.weight * (std::exp(-d * d / (2.0f * g.variance)) / (2.0f * kPi * g.variance));
  return r / sums;
}

namespace {

// The ring around a point of a sphere of radius 1/curvature, sampled: the
// angles x and the profile's weight at each chord. The same for every N.L of
// one curvature, so a table row computes it once.
struct Ring {
  std::vector<float> angle;
  std::vector<glm::vec3> weight;
  glm::dvec3 total{0.0};
};

Ring ringFor(float curvature) {
  const float radius = 1.0f / curvature;
  // Beyond a chord of 16 mm (six standard deviations of the widest Gaussian)
  // the profile is below 1e-9 of its peak: the ring is integrated up to there.
  const float reach = 16.0f >= 2.0f * radius ? kPi : 2.0f * std::asin(16.0f / (2.0f * radius));
  // The narrowest Gaussian (0.08 mm) must be resolved along the ring: steps
  // of at most 0.01 mm of arc, and never fewer than 512.
  const int steps = std::max(512, int(std::ceil(2.0f * reach * radius / 0.01f)));
  const float dx = 2.0f * reach / float(steps);
  Ring ring;
  ring.angle.resize(steps);
  ring.weight.resize(steps);
  for (int i = 0; i < steps; ++i) {
    ring.angle[i] = -reach + (float(i) + 0.5f) * dx;
    ring.weight[i] = skinDiffusionProfile(2.0f * radius * std::sin(0.5f * std::abs(ring.angle[i])));
    ring.total += glm::dvec3(ring.weight[i]);
  }
  return ring;
}

glm::vec3 integrate(const Ring& ring, float nDotL) {
  const float theta = std::acos(std::clamp(nDotL, -1.0f, 1.0f));
  glm::dvec3 lit(0.0);
  for (std::size_t i = 0; i < ring.angle.size(); ++i) lit += glm::dvec3(ring.weight[i]) * double(std::max(std::cos(theta + ring.angle[i]), 0.0f));
  return glm::vec3(lit / ring.total);
}

}  // namespace

glm::vec3 scatteredDiffuse(float nDotL, float curvature) {
  if (curvature <= 1e-4f) return glm::vec3(std::max(nDotL, 0.0f));
  return integrate(ringFor(curvature), nDotL);
}

ScatteringTable tabulateScattering(int width, int height) {
  ScatteringTable t{width, height, std::vector<float>(std::size_t(4) * width * height, 1.0f)};
  tbb::parallel_for(0, height, [&](int y) {
    const float curvature = kMaxScatteringCurvature * float(y) / float(height - 1);
    const Ring ring = curvature <= 1e-4f ? Ring{} : ringFor(curvature);
    for (int x = 0; x < width; ++x) {
      const float nDotL = -1.0f + 2.0f * float(x) / float(width - 1);
      const glm::vec3 d = curvature <= 1e-4f ? glm::vec3(std::max(nDotL, 0.0f)) : integrate(ring, nDotL);
      float* p = &t.rgba[4 * (std::size_t(y) * width + x)];
      p[0] = d.r, p[1] = d.g, p[2] = d.b;
    }
  });
  return t;
}

}  // namespace skg
