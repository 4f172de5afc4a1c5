// Image-based lighting's CPU side: spherical-harmonic irradiance, the
// prefiltered cube, the lobes' directional albedo and the built-in
// environments, against analytic answers and independent integrals.
#include <gtest/gtest.h>

#include "TestQuad.h"

#include <cmath>
#include <random>

#include "preview/EnvironmentLighting.h"
#include "preview/EnvironmentPresets.h"
#include "preview/Lafortune.h"
#include "preview/LobeTable.h"
#include "preview/NormalVariance.h"

using namespace skg;

namespace {

constexpr float kPi = 3.14159265358979f;

cv::Mat constantEnvironment(float value) { return cv::Mat(64, 128, CV_32FC3, cv::Scalar::all(value)); }

cv::Mat skyOnly() {
  cv::Mat m(128, 256, CV_32FC3, cv::Scalar::all(0));
  m.rowRange(0, 64).setTo(cv::Scalar::all(1));
  return m;
}

}  // namespace

TEST(EnvironmentLighting, EquirectAndCubeDirectionsRoundTrip) {
  EXPECT_NEAR(glm::distance(equirectDirection(0.5f, 0.5f), glm::vec3(0, 0, -1)), 0.0f, 1e-6f);  // the centre looks along -z
  EXPECT_NEAR(glm::distance(equirectDirection(0.75f, 0.5f), glm::vec3(1, 0, 0)), 0.0f, 1e-6f);
  EXPECT_NEAR(equirectDirection(0.3f, 0.0f).y, 1.0f, 1e-6f);  // the top row is straight up
  for (float u : {0.1f, 0.4f, 0.9f})
    for (float v : {0.2f, 0.5f, 0.8f}) {
      const glm::vec2 back = equirectCoordinate(equirectDirection(u, v));
      EXPECT_NEAR(back.x, u, 1e-5f);
      EXPECT_NEAR(back.y, v, 1e-5f);
    }
  // GL's cube table: each face's centre is its axis.
  const glm::vec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int f = 0; f < 6; ++f) EXPECT_EQ(cubeDirection(f, 0.5f, 0.5f), axes[f]);
}

TEST(EnvironmentLighting, AConstantEnvironmentGivesPiIrradianceAndConstantLevels) {
  const PrefilteredEnvironment env = prefilterEnvironment(constantEnvironment(0.7f), 32);
  ASSERT_EQ(env.levels.size(), 6u);  // 32, 16, 8, 4, 2, 1
  for (const glm::vec3 n : {glm::vec3(0, 1, 0), glm::vec3(0, 0, 1), glm::normalize(glm::vec3(1, -1, 0.3f))})
    EXPECT_NEAR(irradianceAt(env.irradianceSH, n).y, 0.7f * kPi, 0.005f * kPi);
  for (std::size_t l = 0; l < env.levels.size(); ++l)
    for (const cv::Mat& face : env.levels[l]) {
      double lo, hi;
      cv::minMaxLoc(face.reshape(1), &lo, &hi);
      EXPECT_NEAR(lo, 0.7, 1e-4) << "level " << l;
      EXPECT_NEAR(hi, 0.7, 1e-4) << "level " << l;
    }
  // Diffuse alone: albedo / pi x E = albedo x L.
  const glm::vec3 c = environmentRadiance(env, tabulateLobeAlbedo(test::noLobes()), test::noLobes(), glm::vec3(0.5f, 0.4f, 0.3f), 1.0f,
                                          glm::vec3(0, 0, 1), glm::vec3(0, 0, 1));
  EXPECT_NEAR(c.x, 0.35f, 0.002f);
  EXPECT_NEAR(c.z, 0.21f, 0.002f);
}

TEST(EnvironmentLighting, ASkyHemisphereMatchesTheAnalyticIrradiance) {
  // L = 1 above the horizon: E(n) = pi (1 + n_y) / 2 exactly; nine harmonics stay within a few percent of pi.
  const std::array<glm::vec3, 9> sh = irradianceSHOf(skyOnly());
  for (float ny : {1.0f, 0.5f, 0.0f, -0.5f, -1.0f}) {
    const glm::vec3 n(std::sqrt(1.0f - ny * ny), ny, 0.0f);
    EXPECT_NEAR(irradianceAt(sh, n).x, kPi * (1.0f + ny) / 2.0f, 0.04f * kPi) << "n_y " << ny;
  }
}

TEST(EnvironmentLighting, EachLevelSpreadsABrightSpotAsItsPhongLobe) {
  cv::Mat m(256, 512, CV_32FC3, cv::Scalar::all(0));
  // A 2x2-texel spot along +z (u = 0 and 1 are +z; take the column just right of u = 0).
  m(cv::Rect(0, 127, 2, 2)).setTo(cv::Scalar::all(1000));
  const PrefilteredEnvironment env = prefilterEnvironment(m, 64);
  const glm::vec3 spot(0, 0, 1);
  for (int level : {2, 3, 4}) {
    const float n = kLevelExponent0 / std::pow(4.0f, float(level));
    const float peak = samplePrefiltered(env, spot, float(level)).x;
    ASSERT_GT(peak, 0.0f);
    for (float deg : {8.0f, 16.0f}) {
      const float a = glm::radians(deg);
      // Off the spot in a direction that is not along a cube axis.
      const glm::vec3 d = glm::normalize(glm::vec3(std::sin(a) * 0.6f, std::sin(a) * 0.8f, std::cos(a)));
      const float expected = std::pow(std::cos(a), n);
      if (expected < 0.05f) continue;
      EXPECT_NEAR(samplePrefiltered(env, d, float(level)).x / peak, expected, 0.12f) << "level " << level << ", " << deg << " degrees";
    }
  }
  // A normalised convolution keeps the sphere's mean radiance.
  auto mean = [&](int level) {
    double sum = 0, weight = 0;
    const int size = env.levels[std::size_t(level)][0].rows;
    for (int f = 0; f < 6; ++f)
      for (int j = 0; j < size; ++j)
        for (int i = 0; i < size; ++i) {
          const float s = 2.0f * (float(i) + 0.5f) / float(size) - 1.0f, t = 2.0f * (float(j) + 0.5f) / float(size) - 1.0f;
          const double w = 1.0 / std::pow(1.0 + s * s + t * t, 1.5);
          sum += w * env.levels[std::size_t(level)][std::size_t(f)].at<cv::Vec3f>(j, i)[0];
          weight += w;
        }
    return sum / weight;
  };
  // (From 4x4 faces on, texel-centre sums of a field this peaked are too coarse a quadrature to check.)
  for (int level = 1; level < 4; ++level) EXPECT_NEAR(mean(level) / mean(0), 1.0, 0.03) << "level " << level;
}

TEST(EnvironmentLighting, LobeAlbedoMatchesAMonteCarloIntegralOfTheBrdf) {
  // Independent of the table's quadrature: cosine-weighted samples of the CPU Lafortune reference.
  const LafortuneBrdf skin = LafortuneBrdf::measuredSkin();
  const LobeAlbedoTable table = tabulateLobeAlbedo(skin);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> uni(0.0f, 1.0f);
  const glm::vec3 n(0, 0, 1);
  for (float vz : {0.15f, 0.5f, 0.9f}) {
    const glm::vec3 v(std::sqrt(1.0f - vz * vz), 0.0f, vz);
    glm::dvec3 sum(0.0);
    constexpr int kSamples = 400000;
    for (int k = 0; k < kSamples; ++k) {
      const float r = std::sqrt(uni(rng)), phi = 2.0f * kPi * uni(rng);
      const glm::vec3 u(r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.0f, 1.0f - r * r)));
      sum += glm::dvec3(lafortuneSpecular(skin, u, v, n));  // f u_z / (u_z / pi)
    }
    const glm::vec3 mc = glm::vec3(sum * double(kPi) / double(kSamples));
    const glm::vec3 tab = table.at(0, vz) + table.at(1, vz) + table.at(2, vz);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(tab[c], mc[c], 0.015f * mc[c] + 1e-4f) << "n.v " << vz << " channel " << c;
  }
  // Skin's specular albedo: a few percent head-on, far more toward grazing (design notes).
  const float headOn = (table.at(0, 1.0f) + table.at(1, 1.0f) + table.at(2, 1.0f)).y;
  const float grazing = (table.at(0, 0.1f) + table.at(1, 0.1f) + table.at(2, 0.1f)).y;
  EXPECT_LT(headOn, 0.06f);
  EXPECT_GT(grazing, 3.0f * headOn);
}

TEST(EnvironmentLighting, LobesBelowTheHorizonAreReadAtTheHorizon) {
  const LafortuneBrdf skin = LafortuneBrdf::measuredSkin();
  const glm::vec3 n(0, 0, 1), v = glm::normalize(glm::vec3(1, 0, 1));
  // Lobe 2 (C_xy < 0 < C_z) is a mirror lobe: its peak is the mirror direction.
  EXPECT_NEAR(glm::distance(lobeLookupDirection(skin.lobes[2], v, n), glm::normalize(glm::vec3(-1.02f, 0.0f, 0.704f))), 0.0f, 1e-3f);
  // Lobe 0 (both negative) scatters forward at grazing: read just above the horizon, away from the viewer.
  const glm::vec3 d = lobeLookupDirection(skin.lobes[0], v, n);
  EXPECT_LT(d.x, -0.99f);
  EXPECT_GT(d.z, 0.0f);
  EXPECT_LT(d.z, 0.1f);  // within 6 degrees
}

// The layers seen through a spread of normals, against Monte Carlo over
// normals drawn from the von Mises-Fisher about n (Wood 1994's inversion for
// cos a): the forward lobe's averaged albedo, and the albedo-weighted mean of
// the directions it is read along (its direction and mean length R, which
// sets the level offset); the mirror lobes keep layer 0's albedo and direction
// and widen by their exponent.
TEST(EnvironmentLighting, LobeAlbedoLayersAverageTheLobeOverASpreadOfNormals) {
  const LafortuneBrdf skin = LafortuneBrdf::measuredSkin();
  constexpr int kLayers = 16;
  const LobeAlbedoTable layered = tabulateLobeAlbedo(skin, 32, kLayers), plain = tabulateLobeAlbedo(skin, 32);
  for (float vz : {0.2f, 0.5f, 0.8f})
    for (int lobe = 0; lobe < 3; ++lobe) {
      EXPECT_NEAR(glm::distance(layered.at(lobe, vz), plain.at(lobe, vz)), 0.0f, 1e-6f) << "layer 0 is the lobe at n";
      const glm::vec3 v(std::sqrt(1.0f - vz * vz), 0.0f, vz);
      const glm::vec3 d = lobeLookupDirection(skin.lobes[std::size_t(lobe)], v, glm::vec3(0, 0, 1)), atN = layered.direction(lobe, vz);
      EXPECT_NEAR(atN.x, d.x, 0.02f);
      EXPECT_NEAR(atN.y, d.z, 0.02f);
      EXPECT_FLOAT_EQ(atN.z, 0.0f);
    }
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const LafortuneLobe& forward = skin.lobes[0];
  const double exponent = (forward.n.x + forward.n.y + forward.n.z) / 3.0;
  for (int layer : {4, 8, 12}) {
    const float spread = float(layer) / float(kLayers - 1);
    const double kappa = spreadConcentration(decodeNormalVariance(spread));
    for (float vz : {0.3f, 0.6f, 0.9f}) {
      const glm::vec3 v(std::sqrt(1.0f - vz * vz), 0.0f, vz);
      glm::dvec3 albedo(0.0), direction(0.0);
      double weight = 0.0;
      constexpr int kSamples = 200000;
      for (int k = 0; k < kSamples; ++k) {
        const double xi = uni(rng);
        const double c = std::clamp(1.0 + std::log(xi + (1.0 - xi) * std::exp(-2.0 * kappa)) / kappa, -1.0, 1.0);
        const double s = std::sqrt(std::max(0.0, 1.0 - c * c)), phi = 2.0 * kPi * uni(rng);
        const glm::vec3 n(float(s * std::cos(phi)), float(s * std::sin(phi)), float(c));
        const glm::vec3 a = plain.at(0, std::max(glm::dot(n, v), 0.0f));
        albedo += glm::dvec3(a);
        weight += a.y;
        direction += double(a.y) * glm::dvec3(lobeLookupDirection(forward, v, n));
      }
      const glm::vec3 mc = glm::vec3(albedo / double(kSamples)), tab = layered.at(0, vz, spread);
      for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(tab[ch], mc[ch], 0.03f * mc[ch] + 2e-5f) << "layer " << layer << " n.v " << vz << " channel " << ch;
      const glm::dvec3 mean = direction / weight;
      const double R = glm::length(mean);
      const glm::vec3 dir = layered.direction(0, vz, spread);
      EXPECT_NEAR(std::acos(std::clamp(double(dir.x) * mean.x / R + double(dir.y) * mean.z / R, -1.0, 1.0)) * 180.0 / kPi, 0.0, 2.0)
          << "layer " << layer << " n.v " << vz;
      EXPECT_NEAR(dir.z, 0.5 * std::log2(1.0 + exponent * (1.0 - R)), 0.03) << "layer " << layer << " n.v " << vz;
      EXPECT_GT(dir.z, 0.01f) << "the forward lobe's directions spread with the normals: it reads a wider band than at n";
      // The mirror lobes: layer 0's albedo, widened by spread x exponent x variance.
      for (int lobe = 1; lobe < 3; ++lobe) {
        const LafortuneLobe& l = skin.lobes[std::size_t(lobe)];
        EXPECT_NEAR(glm::distance(layered.at(lobe, vz, spread), plain.at(lobe, vz)), 0.0f, 1e-6f);
        const double widened = 0.5 * std::log2(1.0 + lobeSpread(l.cxy.y, l.cz.y) * (l.n.x + l.n.y + l.n.z) / 3.0 * decodeNormalVariance(spread));
        EXPECT_NEAR(layered.direction(lobe, vz, spread).z, widened, 1e-4);
      }
    }
  }
}

TEST(EnvironmentLighting, BuiltInEnvironmentsAreNormalisedAndLitFromWhereTheySay) {
  for (const std::string name : {"studio", "overcast"}) {
    cv::Mat m = name == "studio" ? studioEnvironment(256) : overcastEnvironment(256);
    normaliseEnvironment(m);
    const std::array<glm::vec3, 9> sh = irradianceSHOf(m);
    float best = 0;
    glm::vec3 bestDir(0);
    for (int i = 0; i < 2000; ++i) {
      const float y = 1.0f - 2.0f * (float(i) + 0.5f) / 2000.0f, r = std::sqrt(1.0f - y * y), phi = float(i) * 2.39996f;
      const glm::vec3 d(r * std::cos(phi), y, r * std::sin(phi));
      const glm::vec3 e = irradianceAt(sh, d);
      if ((e.x + e.y + e.z) / 3 > best) best = (e.x + e.y + e.z) / 3, bestDir = d;
    }
    EXPECT_NEAR(best, 1.0f, 0.01f) << name;
    if (name == "studio") {
      // The key light is above the camera's left, in front of the head.
      EXPECT_LT(bestDir.x, 0.0f);
      EXPECT_GT(bestDir.y, 0.0f);
      EXPECT_GT(bestDir.z, 0.0f);
    } else {
      EXPECT_GT(bestDir.y, 0.95f);  // the overcast sky is brightest overhead
      const glm::vec3 down = irradianceAt(sh, glm::vec3(0, -1, 0));
      EXPECT_LT(down.y, 0.3f);
    }
  }
  EXPECT_EQ(lightingPresetFromName("overcast"), LightingPreset::Overcast);
  EXPECT_THROW(lightingPresetFromName("sunset"), std::invalid_argument);
}

TEST(EnvironmentLighting, BadEnvironmentsAreRejectedWithTheReason) {
  auto message = [](const cv::Mat& m) {
    try {
      prefilterEnvironment(m, 16);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message(cv::Mat(64, 128, CV_8UC3, cv::Scalar::all(1))).find("linear RGB float"), std::string::npos);
  EXPECT_NE(message(cv::Mat(2, 4, CV_32FC3, cv::Scalar::all(1))).find("4x2"), std::string::npos);
  cv::Mat bad = constantEnvironment(1);
  bad.at<cv::Vec3f>(3, 3)[1] = std::nanf("");
  EXPECT_NE(message(bad).find("NaN"), std::string::npos);
  cv::Mat black = constantEnvironment(0);
  EXPECT_THROW(normaliseEnvironment(black), std::invalid_argument);
}
