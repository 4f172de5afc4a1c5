// Pre-integrated skin scattering (preview/SkinScattering.h) against what it
// must be: the profile a unit-energy blur per channel, red widest; flat skin
// Lambertian; curved skin softer and redder at the terminator, with the light
// it reflects over the whole sphere within 5 % of Lambert's.
#include <gtest/gtest.h>

#include <cmath>

#include "preview/SkinScattering.h"

using namespace skg;

namespace {

constexpr double kPi = 3.14159265358979;

// ∫ f(θ) sin θ dθ over [0, π]: what a sphere lit from one side reflects (Lambert: 1/2).
template <class F>
glm::dvec3 overTheSphere(F f) {
  glm::dvec3 s(0.0);
  const int n = 720;
  for (int i = 0; i < n; ++i) {
    const double theta = (i + 0.5) * kPi / n;
    s += glm::dvec3(f(float(std::cos(theta)))) * std::sin(theta) * (kPi / n);
  }
  return s;
}

}  // namespace

TEST(SkinScattering, TheProfileHasUnitEnergyPerChannelAndRedReachesFurthest) {
  glm::dvec3 energy(0.0), meanDistance(0.0);
  for (int i = 0; i < 40000; ++i) {
    const double d = (i + 0.5) * 0.001;  // 0-40 mm
    const glm::dvec3 r = glm::dvec3(skinDiffusionProfile(float(d)));
    energy += r * (2.0 * kPi * d * 0.001);
    meanDistance += r * (2.0 * kPi * d * d * 0.001);
  }
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(energy[c], 1.0, 1e-3) << "channel " << c;
  EXPECT_GT(meanDistance.r, 2.0 * meanDistance.g) << "red scatters furthest in skin";
  EXPECT_GT(meanDistance.g, meanDistance.b);
}

TEST(SkinScattering, FlatSkinIsLambertian) {
  for (float c = -1.0f; c <= 1.0f; c += 0.05f) {
    EXPECT_EQ(scatteredDiffuse(c, 0.0f), glm::vec3(std::max(c, 0.0f)));
    const glm::vec3 gentle = scatteredDiffuse(c, 0.005f);  // a 200 mm radius
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(gentle[ch], std::max(c, 0.0f), 0.01) << c << " channel " << ch;
  }
}

TEST(SkinScattering, ACurvedPatchIsRedderAndWiderAtTheTerminatorAndKeepsItsEnergy) {
  const float curvature = 0.5f;  // a 2 mm radius: a nostril's rim, an ear's helix
  const glm::vec3 past = scatteredDiffuse(-0.1f, curvature);
  EXPECT_GT(past.r, 0.02f) << "light carried past the terminator";
  EXPECT_GT(past.r, 3.0f * past.g);
  EXPECT_GE(past.g, past.b);
  const glm::vec3 before = scatteredDiffuse(0.1f, curvature);
  EXPECT_GT(before.r, 1.15f * 0.1f) << "more than Lambert just before it, in red";
  EXPECT_GT(before.r, 1.15f * before.b);
  // Where the red falls to 1 % of its lit value lies further past the
  // terminator than Lambert's (at N·L = 0) and than the blue's.
  auto edge = [&](int ch) {
    float c = 1.0f;
    while (c > -1.0f && scatteredDiffuse(c, curvature)[ch] > 0.01f) c -= 0.01f;
    return c;
  };
  EXPECT_LT(edge(0), -0.2f);
  EXPECT_LT(edge(0), edge(2));
  for (float k : {0.05f, 0.2f, 0.5f, 1.0f}) {
    const glm::dvec3 e = overTheSphere([&](float c) { return scatteredDiffuse(c, k); });
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(e[ch] / 0.5, 1.0, 0.05) << "curvature " << k << " channel " << ch;
  }
}

TEST(SkinScattering, TheTableSpansNdotLAndCurvatureWithItsFlatRowLambertian) {
  const ScatteringTable t = tabulateScattering(64, 16);
  ASSERT_EQ(t.rgba.size(), 4u * 64 * 16);
  for (int x = 0; x < 64; ++x) EXPECT_FLOAT_EQ(t.at(x, 0).g, std::max(-1.0f + 2.0f * x / 63.0f, 0.0f));
  for (int y = 0; y < 16; ++y)
    for (int x = 1; x < 64; ++x) EXPECT_GE(t.at(x, y).r, t.at(x - 1, y).r - 1e-6f) << "more light, more diffuse: row " << y;
  const glm::vec3 tight = t.at(29, 15);  // N·L ≈ -0.08 at 1/mm
  EXPECT_GT(tight.r, 0.0f);
  EXPECT_EQ(t.at(29, 0), glm::vec3(0.0f));
}
