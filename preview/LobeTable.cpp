#include "LobeTable.h"

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>

#include "nodes/common/Parallel.h"

namespace skg {

LobeTable tabulateLobes(const LafortuneBrdf& brdf, int size) {
  LobeTable t;
  t.size = size;
  t.log2Rgba.assign(std::size_t(size) * size * 4, 0.0f);
  const float step = 2.0f / float(size - 1);
  skg::parallelFor(cv::Range(0, size), [&](const cv::Range& rows) {
    for (int r = rows.start; r < rows.end; ++r) {
      const float mirror = -1.0f + step * float(r);
      float* out = &t.log2Rgba[std::size_t(r) * size * 4];
      for (int c = 0; c < size; ++c) {
        const float cosine = -1.0f + step * float(c);
        const float zz = 0.5f * (cosine + mirror), xy = 0.5f * (cosine - mirror);
        for (int ch = 0; ch < 3; ++ch) {
          float f = 0.0f;
          for (const LafortuneLobe& l : brdf.lobes) {
            const float base = l.cxy[ch] * xy + l.cz[ch] * zz;
            if (base > 0.0f) f += std::exp2(l.n[ch] * std::log2(base));
          }
          out[4 * c + ch] = f > 0.0f ? std::max(std::log2(f), kLobeTableFloorLog2) : kLobeTableFloorLog2;
        }
      }
    }
  });
  return t;
}

glm::vec3 lookUpLobes(const LobeTable& t, const glm::vec3& u, const glm::vec3& v, const glm::vec3& n) {
  const float cosine = glm::dot(u, v), mirror = 2.0f * glm::dot(u, n) * glm::dot(v, n) - cosine;
  // The sampler's arithmetic: texel space = coordinate * size - 0.5, clamped to the edge.
  const float x = std::clamp((lobeTableScale(t.size) * cosine + 0.5f) * float(t.size) - 0.5f, 0.0f, float(t.size - 1));
  const float y = std::clamp((lobeTableScale(t.size) * mirror + 0.5f) * float(t.size) - 0.5f, 0.0f, float(t.size - 1));
  const int x0 = std::min(int(x), t.size - 2), y0 = std::min(int(y), t.size - 2);
  const float fx = x - float(x0), fy = y - float(y0);
  glm::vec3 f;
  for (int ch = 0; ch < 3; ++ch) {
    auto at = [&](int r, int c) { return t.log2Rgba[(std::size_t(r) * t.size + c) * 4 + ch]; };
    const float top = at(y0, x0) + fx * (at(y0, x0 + 1) - at(y0, x0));
    const float bottom = at(y0 + 1, x0) + fx * (at(y0 + 1, x0 + 1) - at(y0 + 1, x0));
    f[ch] = std::exp2(top + fy * (bottom - top));
  }
  return f;
}

}  // namespace skg
