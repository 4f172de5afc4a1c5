// The lights' specular under specular anti-aliasing (PrefilteredLobes.h)
// against its known answer: the lobes times the cosine averaged over the
// normals themselves, by Monte Carlo over bumps with Gaussian slopes (the
// statistics of a blurred height field, as the render test's map).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "preview/Lafortune.h"
#include "preview/NormalVariance.h"
#include "preview/PrefilteredLobes.h"

using namespace skg;

namespace {

struct Expectation {
  glm::dvec3 specular{0.0};  // E[f(u, v; n') max(0, n'.u)]
  float variance = 0.0f;     // Toksvig's s2 of the normals' mean
};

// Normals about `n` whose slopes (along t and b) are Gaussian with `sigma`.
Expectation expectedSpecular(const LafortuneBrdf& brdf, const glm::vec3& u, const glm::vec3& v, const glm::vec3& n, float sigma, std::mt19937& rng, int samples) {
  const glm::vec3 t = glm::normalize(glm::cross(n, std::abs(n.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0))), b = glm::cross(n, t);
  std::normal_distribution<float> slope(0.0f, sigma);
  Expectation e;
  glm::dvec3 mean(0.0);
  for (int i = 0; i < samples; ++i) {
    const glm::vec3 m = glm::normalize(n + slope(rng) * t + slope(rng) * b);
    mean += glm::dvec3(m);
    const float c = glm::dot(m, u);
    if (c > 0.0f) e.specular += glm::dvec3(lafortuneSpecular(brdf, u, v, m)) * double(c);
  }
  e.specular /= double(samples);
  e.variance = toksvigVariance(float(glm::length(mean / double(samples))));
  return e;
}

// The same tables with every lobe on the spread's mean clamped cosine (what
// the mirror lobes took before they took the lit normal's).
glm::vec3 onTheMeanNormalsCosine(const PrefilteredLobeTables& t, const DiffuseSpreadTable& spread, const glm::vec3& u, const glm::vec3& v, const glm::vec3& n,
                                 float variance) {
  const float cosine = lookUpDiffuseSpread(spread, glm::dot(n, u), variance);
  return (lookUpLobes(t.mirror, u, v, n, mirrorSpreadVariance(variance, glm::dot(n, v))) + lookUpLobes(t.other, u, v, n)) * cosine;
}

glm::vec3 upperHemisphere(std::mt19937& rng) {
  std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
  const float z = 0.05f + 0.95f * uniform(rng), phi = 6.2831853f * uniform(rng), r = std::sqrt(1.0f - z * z);
  return {r * std::cos(phi), r * std::sin(phi), z};
}

}  // namespace

TEST(PrefilteredLobes, SkinsMirrorLobesAreSplitFromItsForwardScatteringLobe) {
  const LafortuneBrdf skin = LafortuneBrdf::measuredSkin();
  EXPECT_FALSE(isMirrorLobe(skin.lobes[0])) << "lobe 0: u.v alone, forward scattering";
  EXPECT_TRUE(isMirrorLobe(skin.lobes[1]));
  EXPECT_TRUE(isMirrorLobe(skin.lobes[2]));
  const SplitLobes split = splitLobes(skin);
  EXPECT_EQ(split.mirror.lobes[1], skin.lobes[1]);
  EXPECT_EQ(split.mirror.lobes[2], skin.lobes[2]);
  EXPECT_EQ(split.other.lobes[0], skin.lobes[0]);
  EXPECT_EQ(split.mirror.lobes[0].cz, glm::vec3(0.0f));
  EXPECT_EQ(split.other.lobes[1].cxy, glm::vec3(0.0f));
  // The widest mirror lobe is lobe 1 (exponent about 4), not the sharp lobe 2 (about 64).
  const MirrorLobeShape shape = widestMirrorLobe(skin);
  EXPECT_FLOAT_EQ(shape.n, skin.lobes[1].n.y);
  EXPECT_FLOAT_EQ(shape.b, 0.5f * (skin.lobes[1].cz.y - skin.lobes[1].cxy.y));
  LafortuneBrdf none = skin;
  none.lobes[1] = none.lobes[2] = none.lobes[0];
  EXPECT_EQ(widestMirrorLobe(none).n, 0.0f) << "no mirror lobe: the mirror cosine is the mean normal's";
  EXPECT_NEAR(mirrorLobeCosine(widestMirrorLobe(none), glm::vec3(0.6f, 0, 0.8f), glm::vec3(0, 0, 1), glm::vec3(0, 0, 1), 0.1f), 0.8f, 1e-6f);
}

TEST(PrefilteredLobes, MirrorDirectionsSpreadLessAcrossThePlaneOfTheNormalAndTheView) {
  EXPECT_NEAR(mirrorSpreadVariance(0.05f, 1.0f), 0.05f, 1e-6f) << "seen head on, as spread as the normals";
  EXPECT_EQ(mirrorSpreadVariance(0.05f, 0.0f), 0.0f) << "grazing: a tilt across the plane does not turn the mirror direction";
  EXPECT_LT(mirrorSpreadVariance(0.05f, 0.5f), mirrorSpreadVariance(0.05f, 0.8f));
  EXPECT_NEAR(mirrorSpreadVariance(0.05f, 0.5f) / (1.0f + mirrorSpreadVariance(0.05f, 0.5f)), 0.5f * 0.05f / 1.05f, 1e-6f) << "per-axis variance s2 / (1 + s2) times n.v";
  EXPECT_NEAR(spreadConcentration(0.25), 5.0, 1e-12) << "mean length 1 / (1 + s2) = 0.8: coth k - 1/k = 0.8 near k = 5";
}

TEST(PrefilteredLobes, WithoutASpreadTheyAreTheLobesTimesTheCosine) {
  const LafortuneBrdf skin = LafortuneBrdf::measuredSkin();
  const PrefilteredLobeTables t = tabulatePrefilteredLobes(skin);
  const DiffuseSpreadTable spread = tabulateDiffuseSpread();
  std::mt19937 rng(3);
  int compared = 0;
  for (int i = 0; i < 200; ++i) {
    const glm::vec3 u = upperHemisphere(rng), v = upperHemisphere(rng), n(0, 0, 1);
    const glm::vec3 exact = lafortuneSpecular(skin, u, v, n) * std::max(0.0f, u.z), got = prefilteredSpecular(t, spread, u, v, n, 0.0f);
    for (int c = 0; c < 3; ++c)
      if (exact[c] > 1e-3f) {
        EXPECT_NEAR(got[c], exact[c], 0.012f * exact[c]) << "u.v " << glm::dot(u, v);
        ++compared;
      }
  }
  EXPECT_GT(compared, 200);
}

// 14 degrees off the mirror configuration, in the plane of the light and
// the view, lit from behind-side as the render test's second view: the
// bumps that light skin's wide mirror lobe face the half vector, and their
// cosine with the light is larger than the mean normal's. (At any one
// configuration the spread's shape, vMF in the tables and Gaussian slopes
// here, leaves errors of a few to 10 %; the test below takes them over many.)
TEST(PrefilteredLobes, OffTheMirrorConfigurationTheLobesTakeTheLitNormalsCosine) {
  LafortuneBrdf wide = LafortuneBrdf::measuredSkin();
  wide.lobes[0] = wide.lobes[2] = {glm::vec3(0), glm::vec3(0), glm::vec3(1)};
  const PrefilteredLobeTables t = tabulatePrefilteredLobes(wide);
  const DiffuseSpreadTable spread = tabulateDiffuseSpread();
  const glm::vec3 u = glm::normalize(glm::vec3(0.28f, 0.19f, -0.94f)), v = glm::normalize(glm::vec3(0.87f, 0.09f, 0.5f)), h = glm::normalize(u + v);
  const glm::vec3 towardsV = glm::normalize(glm::cross(glm::normalize(glm::cross(h, v)), h));
  std::mt19937 rng(5);
  for (const float tilt : {0.0f, 0.25f}) {
    const glm::vec3 n = glm::normalize(h * std::cos(tilt) + towardsV * std::sin(tilt));
    const Expectation e = expectedSpecular(wide, u, v, n, 0.27f, rng, 200000);
    const float model = prefilteredSpecular(t, spread, u, v, n, e.variance).y, before = onTheMeanNormalsCosine(t, spread, u, v, n, e.variance).y;
    const float truth = float(e.specular.y);
    std::printf("tilt %.2f rad, s2 %.3f: expected %.5f, prefiltered %.5f (%+.1f %%), on the mean normal's cosine %.5f (%+.1f %%)\n", tilt, e.variance, truth, model,
                100.0f * (model / truth - 1.0f), before, 100.0f * (before / truth - 1.0f));
    if (tilt == 0.0f) {
      EXPECT_NEAR(model, truth, 0.1f * truth) << "measured +7.8 %: on the half vector both cosines are the mean normal's";
    } else {
      EXPECT_NEAR(model, truth, 0.15f * truth) << "measured -10.4 %";
      EXPECT_LT(before, 0.75f * truth) << "the mean normal's cosine: measured -32.5 %";
    }
  }
}

// Over random lights and views above the mean normal: the prefiltered
// lobes against the expectation, in the share of the expected specular they
// miss or add (each bucket of u.v summed over configurations and channels).
TEST(PrefilteredLobes, OverRandomLightsAndViewsTheyMatchMonteCarloOverGaussianSlopeBumps) {
  const LafortuneBrdf skin = LafortuneBrdf::measuredSkin();
  const PrefilteredLobeTables t = tabulatePrefilteredLobes(skin);
  const DiffuseSpreadTable spread = tabulateDiffuseSpread();
  std::mt19937 rng(7);
  struct Bucket {
    double truth = 0, error = 0, signedError = 0, errorBefore = 0, errorPlain = 0;
  } front, side;
  for (int i = 0; i < 300; ++i) {
    const glm::vec3 u = upperHemisphere(rng), v = upperHemisphere(rng), n(0, 0, 1);
    const float cosUV = glm::dot(u, v);
    if (cosUV < -0.3f) continue;  // forward scattering: next to nothing lights it from these directions
    Bucket& b = cosUV > 0.5f ? front : side;
    const Expectation e = expectedSpecular(skin, u, v, n, 0.27f, rng, 20000);
    const glm::vec3 model = prefilteredSpecular(t, spread, u, v, n, e.variance), before = onTheMeanNormalsCosine(t, spread, u, v, n, e.variance);
    const glm::vec3 plain = lafortuneSpecular(skin, u, v, n) * std::max(0.0f, u.z);
    for (int c = 0; c < 3; ++c) {
      b.truth += e.specular[c];
      b.error += std::abs(model[c] - e.specular[c]);
      b.signedError += model[c] - e.specular[c];
      b.errorBefore += std::abs(before[c] - e.specular[c]);
      b.errorPlain += std::abs(plain[c] - e.specular[c]);
    }
  }
  for (const auto& [name, b] : {std::pair<const char*, const Bucket&>{"u.v > 0.5", front}, {"-0.3 < u.v < 0.5", side}})
    std::printf("%s: prefiltered %.3f (%+.3f) of the expected specular, on the mean normal's cosine %.3f, unfiltered %.3f\n", name, b.error / b.truth,
                b.signedError / b.truth, b.errorBefore / b.truth, b.errorPlain / b.truth);
  EXPECT_LT(std::abs(front.signedError), 0.03 * front.truth) << "measured -0.4 %";
  EXPECT_LT(std::abs(side.signedError), 0.03 * side.truth) << "measured -0.2 %";
  EXPECT_LT(front.error, 0.12 * front.truth) << "measured 0.100";
  EXPECT_LT(side.error, 0.18 * side.truth) << "measured 0.156";
  EXPECT_LT(front.error, 0.8 * front.errorBefore) << "every lobe on the mean normal's cosine: measured 0.152";
  EXPECT_LT(side.error, side.errorBefore) << "every lobe on the mean normal's cosine: measured 0.179";
  EXPECT_LT(front.error, 0.2 * front.errorPlain) << "unfiltered lobes on the mean normal: measured 0.784";
}
