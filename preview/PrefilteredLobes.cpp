#include "PrefilteredLobes.h"

#include <algorithm>
#include <cmath>

#include "NormalVariance.h"

namespace skg {

namespace {

const LafortuneLobe kNoLobe{glm::vec3(0.0f), glm::vec3(0.0f), glm::vec3(1.0f)};

}  // namespace

bool isMirrorLobe(const LafortuneLobe& lobe) {
  for (int c = 0; c < 3; ++c)
    if (lobeSpread(lobe.cxy[c], lobe.cz[c]) >= 1.0f) return true;
  return false;
}

SplitLobes splitLobes(const LafortuneBrdf& brdf) {
  SplitLobes s{brdf, brdf};
  for (std::size_t i = 0; i < brdf.lobes.size(); ++i) (isMirrorLobe(brdf.lobes[i]) ? s.other : s.mirror).lobes[i] = kNoLobe;
  return s;
}

MirrorLobeShape widestMirrorLobe(const LafortuneBrdf& brdf) {
  MirrorLobeShape widest;
  float sharpness = INFINITY;
  for (const LafortuneLobe& l : brdf.lobes) {
    if (!isMirrorLobe(l)) continue;
    const float a = 0.5f * (l.cxy.y + l.cz.y), b = 0.5f * (l.cz.y - l.cxy.y);
    if (b <= 0.0f || b * l.n.y >= sharpness) continue;
    sharpness = b * l.n.y;
    widest = {a, b, l.n.y};
  }
  return widest;
}

float mirrorSpreadVariance(float variance, float cosNV) {
  const float share = variance / (1.0f + variance) * std::max(cosNV, 0.0f);
  return share / (1.0f - share);
}

float mirrorLobeCosine(const MirrorLobeShape& shape, const glm::vec3& u, const glm::vec3& v, const glm::vec3& n, float variance) {
  const float cosUV = glm::dot(u, v), peak = shape.a * cosUV + shape.b;
  const float precision = peak > 1e-3f ? 4.0f * shape.b * shape.n / peak : 0.0f;
  glm::vec3 h = u + v;
  h *= 1.0f / std::sqrt(std::max(glm::dot(h, h), 1e-8f));  // 0 where u = -v
  glm::vec3 across = glm::cross(u, v);
  across *= 1.0f / std::sqrt(std::max(glm::dot(across, across), 1e-12f));
  const float cos2Beta = std::max(0.0f, 0.5f * (1.0f + cosUV));
  // The mode of the product of the spread (concentration k about n) and the
  // lobe (precision P about h, P cos^2(beta) across the plane of u and v).
  const float k = float(spreadConcentration(std::max(variance, 1e-8f)));
  const float alongShare = precision / (k + precision), acrossShare = precision * cos2Beta / (k + precision * cos2Beta);
  const glm::vec3 d = h - n, dAcross = glm::dot(d, across) * across;
  const glm::vec3 m = n + alongShare * (d - dAcross) + acrossShare * dAcross;
  return std::max(0.0f, glm::dot(m, u)) / std::max(glm::length(m), 1e-20f);
}

float lookUpDiffuseSpread(const DiffuseSpreadTable& t, float cosine, float variance) {
  const float x = std::clamp(0.5f * (cosine + 1.0f) * float(t.size - 1), 0.0f, float(t.size - 1));
  const float y = std::clamp(encodeNormalVariance(variance) * float(t.layers - 1), 0.0f, float(t.layers - 1));
  const int x0 = std::min(int(x), t.size - 2), y0 = std::min(int(y), t.layers - 2);
  const float fx = x - float(x0), fy = y - float(y0);
  auto at = [&](int r, int c) { return t.rgba[(std::size_t(r) * t.size + c) * 4]; };
  const float top = at(y0, x0) + fx * (at(y0, x0 + 1) - at(y0, x0)), bottom = at(y0 + 1, x0) + fx * (at(y0 + 1, x0 + 1) - at(y0 + 1, x0));
  return top + fy * (bottom - top);
}

PrefilteredLobeTables tabulatePrefilteredLobes(const LafortuneBrdf& brdf, int size, int layers) {
  const SplitLobes split = splitLobes(brdf);
  return {tabulateLobes(split.mirror, size, layers), tabulateLobes(split.other, size, 1), widestMirrorLobe(brdf)};
}

glm::vec3 prefilteredSpecular(const PrefilteredLobeTables& t, const DiffuseSpreadTable& spread, const glm::vec3& u, const glm::vec3& v, const glm::vec3& n,
                              float variance) {
  const float cosine = lookUpDiffuseSpread(spread, glm::dot(n, u), variance);
  if (!(cosine > 0.0f)) return glm::vec3(0.0f);
  return lookUpLobes(t.mirror, u, v, n, mirrorSpreadVariance(variance, glm::dot(n, v))) * mirrorLobeCosine(t.shape, u, v, n, variance) + lookUpLobes(t.other, u, v, n) * cosine;
}

}  // namespace skg
