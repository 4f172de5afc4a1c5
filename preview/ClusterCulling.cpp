#include "ClusterCulling.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace skg {

namespace {

// 10 bits of x, y, z interleaved.
std::uint32_t mortonCode(const glm::vec3& unit) {
  auto spread = [](std::uint32_t v) {
    v = (v | (v << 16)) & 0x030000FFu;
    v = (v | (v << 8)) & 0x0300F00Fu;
    v = (v | (v << 4)) & 0x030C30C3u;
    return (v | (v << 2)) & 0x09249249u;
  };
  const glm::uvec3 q = glm::uvec3(glm::clamp(unit, 0.0f, 1.0f) * 1023.0f);
  return spread(q.x) | (spread(q.y) << 1) | (spread(q.z) << 2);
}

}  // namespace

std::vector<glm::uvec3> spatiallyCoherentOrder(const std::vector<glm::vec3>& p, const std::vector<glm::uvec3>& triangles) {
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  for (const glm::vec3& v : p) {
    lo = glm::min(lo, v);
    hi = glm::max(hi, v);
  }
  const glm::vec3 extent = glm::max(hi - lo, glm::vec3(1e-12f));
  std::vector<std::pair<std::uint32_t, std::uint32_t>> keyed(triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const glm::vec3 c = (p[triangles[t].x] + p[triangles[t].y] + p[triangles[t].z]) / 3.0f;
    keyed[t] = {mortonCode((c - lo) / extent), std::uint32_t(t)};
  }
  std::stable_sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<glm::uvec3> ordered(triangles.size());
  for (std::size_t i = 0; i < keyed.size(); ++i) ordered[i] = triangles[keyed[i].second];
  return ordered;
}

std::vector<TriangleCluster> buildTriangleClusters(const std::vector<glm::vec3>& p, const std::vector<glm::uvec3>& triangles,
                                                   int trianglesPerCluster) {
  std::vector<TriangleCluster> clusters;
  const int n = static_cast<int>(triangles.size());
  for (int first = 0; first < n; first += trianglesPerCluster) {
    TriangleCluster c;
    c.first = first;
    c.count = std::min(trianglesPerCluster, n - first);
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max()), normalSum(0.0f);
    std::vector<glm::vec3> normals;
    for (int t = first; t < first + c.count; ++t) {
      const glm::vec3 a = p[triangles[t].x], b = p[triangles[t].y], d = p[triangles[t].z];
      lo = glm::min(lo, glm::min(a, glm::min(b, d)));
      hi = glm::max(hi, glm::max(a, glm::max(b, d)));
      const glm::vec3 cross = glm::cross(b - a, d - a);
      const float area2 = glm::length(cross);
      if (area2 > 0.0f) {  // a degenerate triangle is never drawn: it constrains nothing
        normals.push_back(cross / area2);
        normalSum += normals.back();
      }
    }
    c.centre = 0.5f * (lo + hi);
    for (int t = first; t < first + c.count; ++t)
      for (int k = 0; k < 3; ++k) c.radius = std::max(c.radius, glm::length(p[triangles[t][k]] - c.centre));
    const float len = glm::length(normalSum);
    if (len > 1e-6f && !normals.empty()) {
      c.axis = normalSum / len;
      float minCos = 1.0f;
      for (const glm::vec3& nf : normals) minCos = std::min(minCos, glm::dot(nf, c.axis));
      // A small margin for rounding: culling must stay conservative.
      c.halfAngle = std::acos(std::clamp(minCos, -1.0f, 1.0f)) + 1e-3f;
    }
    clusters.push_back(c);
  }
  return clusters;
}

bool clusterFacesAway(const TriangleCluster& c, const glm::vec3& eye) {
  if (c.halfAngle >= 1.5707963f) return false;
  const glm::vec3 toCentre = c.centre - eye;
  const float distance = glm::length(toCentre);
  if (distance <= c.radius * 1.001f) return false;
  // cull iff angle(axis, toCentre) <= 90 deg - alpha - beta, i.e. cos(angle) >= sin(alpha + beta)
  const float beta = std::asin(std::min(1.0f, c.radius / distance));
  if (c.halfAngle + beta >= 1.5707963f) return false;
  return glm::dot(c.axis, toCentre / distance) >= std::sin(c.halfAngle + beta);
}

std::vector<glm::ivec2> visibleTriangleRuns(const std::vector<TriangleCluster>& clusters, const glm::vec3& eye) {
  std::vector<glm::ivec2> runs;
  for (const TriangleCluster& c : clusters) {
    if (clusterFacesAway(c, eye)) continue;
    if (!runs.empty() && runs.back().x + runs.back().y == c.first) runs.back().y += c.count;
    else runs.emplace_back(c.first, c.count);
  }
  return runs;
}

}  // namespace skg
