#include "MikkTSpace.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "common/Vectors.h"

namespace skg {
namespace {

constexpr float kMinUvArea = 1e-14f;    // twice the signed UV area, UV units squared
constexpr float kMinLength = 1e-20f;

struct TriangleBasis {
  glm::vec3 s{0}, t{0};  // unit directions of dP/du and dP/dv
  bool preserving = true;  // signed UV area > 0
  bool contributes = false;
};

TriangleBasis triangleBasis(const MeshData& m, const glm::uvec3& tri) {
  TriangleBasis b;
  if (tri.x == tri.y || tri.y == tri.z || tri.x == tri.z) return b;
  const glm::vec3 e1 = m.positions[tri.y] - m.positions[tri.x], e2 = m.positions[tri.z] - m.positions[tri.x];
  const glm::vec2 d1 = m.uvs[tri.y] - m.uvs[tri.x], d2 = m.uvs[tri.z] - m.uvs[tri.x];
  const float area = d1.x * d2.y - d1.y * d2.x;
  b.preserving = area > 0.0f;
  // dP/du and dP/dv times the signed area; the sign is restored below.
  const glm::vec3 s = e1 * d2.y - e2 * d1.y, t = e2 * d1.x - e1 * d2.x;
  const float sign = b.preserving ? 1.0f : -1.0f;
  const float ls = glm::length(s), lt = glm::length(t);
  b.contributes = std::abs(area) > kMinUvArea && ls > kMinLength && lt > kMinLength && std::isfinite(area) &&
                  glm::length(glm::cross(e1, e2)) > kMinLength;
  if (b.contributes) {
    b.s = s * (sign / ls);
    b.t = t * (sign / lt);
  }
  return b;
}

// The corner's angle, measured in the plane of its normal n.
float cornerAngle(const MeshData& m, const glm::uvec3& tri, int k, const glm::vec3& n) {
  const unsigned v = tri[k], a = tri[(k + 1) % 3], b = tri[(k + 2) % 3];
  glm::vec3 ea = m.positions[a] - m.positions[v], eb = m.positions[b] - m.positions[v];
  ea = safeNormalize(ea - n * glm::dot(n, ea), glm::vec3(0));
  eb = safeNormalize(eb - n * glm::dot(n, eb), glm::vec3(0));
  return std::acos(std::clamp(glm::dot(ea, eb), -1.0f, 1.0f));
}

bool shareEdgeAt(const glm::uvec3& a, const glm::uvec3& b, unsigned vertex) {
  for (int i = 0; i < 3; ++i) {
    if (a[i] == vertex) continue;
    for (int j = 0; j < 3; ++j)
      if (b[j] == a[i]) return true;
  }
  return false;
}

// Union-find over a vertex's few corners.
int findRoot(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

}  // namespace

std::vector<glm::vec4> mikkTSpaceCornerTangents(const MeshData& m) {
  const std::size_t nt = m.triangles.size(), nv = m.positions.size();
  std::vector<TriangleBasis> basis(nt);
  for (std::size_t f = 0; f < nt; ++f) basis[f] = triangleBasis(m, m.triangles[f]);

  // Corners by vertex (counting sort).
  std::vector<unsigned> start(nv + 1, 0);
  for (const glm::uvec3& t : m.triangles)
    for (int k = 0; k < 3; ++k) ++start[t[k] + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<unsigned> corners(nt * 3), fill(start.begin(), start.end() - 1);
  for (std::size_t f = 0; f < nt; ++f)
    for (int k = 0; k < 3; ++k) corners[fill[m.triangles[f][k]]++] = static_cast<unsigned>(f * 3 + k);

  std::vector<glm::vec4> out(nt * 3);
  std::vector<int> parent;
  std::vector<glm::vec3> sum;
  std::vector<int> size;
  for (std::size_t v = 0; v < nv; ++v) {
    const unsigned first = start[v], count = start[v + 1] - first;
    if (!count) continue;
    const glm::vec3 n = safeNormalize(m.normals[v], glm::vec3(0, 0, 1));
    parent.resize(count);
    std::iota(parent.begin(), parent.end(), 0);
    for (unsigned i = 0; i < count; ++i) {
      const unsigned fi = corners[first + i] / 3;
      if (!basis[fi].contributes) continue;
      for (unsigned j = i + 1; j < count; ++j) {
        const unsigned fj = corners[first + j] / 3;
        if (!basis[fj].contributes || basis[fi].preserving != basis[fj].preserving) continue;
        if (shareEdgeAt(m.triangles[fi], m.triangles[fj], static_cast<unsigned>(v)))
          parent[findRoot(parent, i)] = findRoot(parent, j);
      }
    }
    sum.assign(count, glm::vec3(0));
    size.assign(count, 0);
    for (unsigned i = 0; i < count; ++i) {
      const unsigned c = corners[first + i], f = c / 3;
      if (!basis[f].contributes) continue;
      const glm::vec3 s = safeNormalize(basis[f].s - n * glm::dot(n, basis[f].s), glm::vec3(0));
      const int root = findRoot(parent, i);
      sum[root] += s * cornerAngle(m, m.triangles[f], static_cast<int>(c % 3), n);
      ++size[root];
    }
    int largest = -1;
    for (unsigned i = 0; i < count; ++i)
      if (size[i] && (largest < 0 || size[i] > size[largest])) largest = static_cast<int>(i);
    const glm::vec3 fallback = orthogonalTo(n);
    for (unsigned i = 0; i < count; ++i) {
      const unsigned c = corners[first + i], f = c / 3;
      const int root = basis[f].contributes ? findRoot(parent, i) : largest;
      if (root < 0) {
        out[c] = glm::vec4(fallback, 1.0f);
        continue;
      }
      const unsigned rootFace = corners[first + root] / 3;
      // Every member of a group has the orientation of its root's triangle.
      out[c] = glm::vec4(safeNormalize(sum[root], fallback), basis[rootFace].preserving ? 1.0f : -1.0f);
    }
  }
  return out;
}

TangentMesh weldCornerTangents(const MeshData& m, const std::vector<glm::vec4>& cornerTangents) {
  TangentMesh out;
  out.mesh.triangles.resize(m.triangles.size());
  // Per source vertex, the first new vertex made for it; further ones for the
  // same source follow in a chain (a vertex rarely has more than two).
  std::vector<int> head(m.positions.size(), -1);
  std::vector<int> next;
  for (std::size_t f = 0; f < m.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const unsigned v = m.triangles[f][k];
      const glm::vec4& t = cornerTangents[f * 3 + k];
      int found = head[v];
      while (found >= 0 && out.tangents[found] != t) found = next[found];
      if (found < 0) {
        found = static_cast<int>(out.tangents.size());
        out.mesh.positions.push_back(m.positions[v]);
        out.mesh.normals.push_back(m.normals[v]);
        out.mesh.uvs.push_back(m.uvs[v]);
        out.tangents.push_back(t);
        out.sourceVertex.push_back(v);
        next.push_back(head[v]);
        head[v] = found;
      }
      out.mesh.triangles[f][k] = static_cast<unsigned>(found);
    }
  return out;
}

}  // namespace skg
