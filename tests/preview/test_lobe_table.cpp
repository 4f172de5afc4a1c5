// The tabulated lobes against the analytic Lafortune evaluation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "preview/LobeTable.h"

using namespace skg;

namespace {

glm::vec3 hemisphere(std::mt19937& rng, float minZ) {
  std::uniform_real_distribution<float> z(minZ, 1.0f), phi(0.0f, 6.2831853f);
  const float cz = z(rng), s = std::sqrt(std::max(0.0f, 1.0f - cz * cz)), p = phi(rng);
  return {s * std::cos(p), s * std::sin(p), cz};
}

// The largest error relative to the lobes' value, over random light and
// view directions where the lobes give at least `floor`.
float worstRelativeError(const LobeTable& t, const LafortuneBrdf& brdf, float floor, int* counted = nullptr) {
  std::mt19937 rng(7);
  float worst = 0.0f;
  int n = 0;
  for (int i = 0; i < 200000; ++i) {
    // The light above the (per-pixel) normal; the viewer may be below it, as bumps allow.
    const glm::vec3 u = hemisphere(rng, 0.0f), v = hemisphere(rng, -0.3f);
    const glm::vec3 exact = lafortuneSpecular(brdf, u, v, glm::vec3(0, 0, 1));
    const glm::vec3 table = lookUpLobes(t, u, v, glm::vec3(0, 0, 1));
    for (int c = 0; c < 3; ++c)
      if (exact[c] >= floor) {
        worst = std::max(worst, std::abs(table[c] - exact[c]) / exact[c]);
        ++n;
      }
  }
  if (counted) *counted = n;
  return worst;
}

}  // namespace

TEST(LobeTable, MatchesTheAnalyticLobesWithinOnePercent) {
  const LafortuneBrdf skin = LafortuneBrdf::measuredSkin();
  const LobeTable t = tabulateLobes(skin, 256);
  int counted = 0;
  const float worst = worstRelativeError(t, skin, 1e-4f, &counted);
  std::printf("256^2 table: worst relative error %.4f%% over %d channel samples >= 1e-4\n", 100 * worst, counted);
  EXPECT_GT(counted, 100000);
  // Measured 0.67 %, where the sharp lobe hands over to the broad ones near grazing mirror directions.
  EXPECT_LT(worst, 0.008f);
}

TEST(LobeTable, ACoarseTableIsMeasurablyWorse) {
  // The bound above is the table's resolution at work, not a loose test.
  const LafortuneBrdf skin = LafortuneBrdf::measuredSkin();
  EXPECT_GT(worstRelativeError(tabulateLobes(skin, 32), skin, 1e-4f), 4 * worstRelativeError(tabulateLobes(skin, 256), skin, 1e-4f));
}

TEST(LobeTable, GridNodesAreExactAndEmptyLobesAreZero) {
  LafortuneBrdf b = LafortuneBrdf::measuredSkin();
  const LobeTable t = tabulateLobes(b, 65);
  // Light and viewer mirror images, 30 degrees either side of the normal:
  // u.v = cos 60 = 0.5 and the mirror cosine 1, both on the grid (step 2/64).
  const float d = glm::radians(30.0f);
  const glm::vec3 n(0, 0, 1), u(std::sin(d), 0, std::cos(d)), v(-std::sin(d), 0, std::cos(d));
  const glm::vec3 exact = lafortuneSpecular(b, u, v, n), got = lookUpLobes(t, u, v, n);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], exact[c], 1e-5f * exact[c]);
  // Lobes that never turn on: the floor, which reads as (almost) zero.
  for (LafortuneLobe& l : b.lobes) l.cxy = l.cz = glm::vec3(0.0f);
  const glm::vec3 none = lookUpLobes(tabulateLobes(b, 16), u, glm::normalize(glm::vec3(0.3f, 0.2f, 0.9f)), n);
  EXPECT_LT(glm::length(none), 1e-11f);
}

TEST(LobeTable, EditedLobesChangeTheTable) {
  LafortuneBrdf b = LafortuneBrdf::measuredSkin();
  const glm::vec3 n(0, 0, 1), u = glm::normalize(glm::vec3(0.6f, 0, 0.8f)), v = glm::normalize(glm::vec3(-0.5f, 0.1f, 0.8f));
  const glm::vec3 before = lookUpLobes(tabulateLobes(b, 64), u, v, n);
  b.lobes[2].n = glm::vec3(20.0f);  // a broader highlight
  const glm::vec3 after = lookUpLobes(tabulateLobes(b, 64), u, v, n);
  EXPECT_GT(after.x, 1.5f * before.x);
  EXPECT_LT(worstRelativeError(tabulateLobes(b, 256), b, 1e-4f), 0.008f);
}
