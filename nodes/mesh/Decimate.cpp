#include "Decimate.h"

#include <algorithm>
#include <cmath>
#include <queue>
#include <tuple>

namespace skg {
namespace {

// A symmetric 4x4 quadric, its 10 distinct entries.
struct Quadric {
  double a[10] = {};
  void addPlane(const glm::dvec3& n, double d, double w) {
    const double p[4] = {n.x, n.y, n.z, d};
    int k = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = i; j < 4; ++j) a[k++] += w * p[i] * p[j];
  }
  void add(const Quadric& o) {
    for (int k = 0; k < 10; ++k) a[k] += o.a[k];
  }
  double error(const glm::dvec3& v) const {
    const double p[4] = {v.x, v.y, v.z, 1.0};
    double e = 0;
    int k = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = i; j < 4; ++j) e += (i == j ? 1.0 : 2.0) * a[k++] * p[i] * p[j];
    return e;
  }
};

double quality(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  const double area = 0.5 * glm::length(glm::cross(b - a, c - a));
  const double edges = glm::dot(b - a, b - a) + glm::dot(c - b, c - b) + glm::dot(a - c, a - c);
  return edges > 0 ? 4.0 * std::sqrt(3.0) * area / edges : 0.0;
}

struct Candidate {
  double cost;
  unsigned a, b;
  unsigned stampA, stampB;
  bool operator>(const Candidate& o) const { return std::tie(cost, a, b) > std::tie(o.cost, o.a, o.b); }
};

}  // namespace

MeshData decimateMesh(const MeshData& mesh, const DecimateOptions& options) {
  const std::size_t V = mesh.positions.size();
  std::vector<glm::dvec3> p(V);
  for (std::size_t v = 0; v < V; ++v) p[v] = glm::dvec3(mesh.positions[v]);
  std::vector<glm::uvec3> tri = mesh.triangles;
  std::vector<char> triAlive(tri.size(), 1), vertAlive(V, 1);
  std::vector<std::vector<unsigned>> around(V);
  std::vector<Quadric> q(V);
  for (unsigned t = 0; t < tri.size(); ++t) {
    const glm::dvec3 n = glm::cross(p[tri[t].y] - p[tri[t].x], p[tri[t].z] - p[tri[t].x]);
    const double len = glm::length(n);
    for (int k = 0; k < 3; ++k) around[tri[t][k]].push_back(t);
    if (len <= 0) continue;
    const glm::dvec3 u = n / len;
    for (int k = 0; k < 3; ++k) q[tri[t][k]].addPlane(u, -glm::dot(u, p[tri[t].x]), 0.5 * len);
  }
  std::vector<unsigned> stamp(V, 0);
  auto placed = [&](unsigned a, unsigned b) {
    const glm::dvec3 m = 0.5 * (p[a] + p[b]);
    return options.project ? options.project(m) : m;
  };
  std::priority_queue<Candidate, std::vector<Candidate>, std::greater<Candidate>> heap;
  auto push = [&](unsigned a, unsigned b) {
    if (a > b) std::swap(a, b);
    Quadric s = q[a];
    s.add(q[b]);
    const glm::dvec3 m = 0.5 * (p[a] + p[b]);  // costed at the midpoint: projecting every candidate would dominate
    heap.push({std::max(0.0, s.error(m)), a, b, stamp[a], stamp[b]});
  };
  auto neighbours = [&](unsigned v) {
    std::vector<unsigned> n;
    for (unsigned t : around[v])
      if (triAlive[t])
        for (int k = 0; k < 3; ++k)
          if (tri[t][k] != v) n.push_back(tri[t][k]);
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
    return n;
  };
  for (unsigned v = 0; v < V; ++v)
    for (unsigned w : neighbours(v))
      if (v < w) push(v, w);

  std::size_t alive = V;
  while (alive > options.targetVertices && !heap.empty()) {
    const Candidate c = heap.top();
    heap.pop();
    if (!vertAlive[c.a] || !vertAlive[c.b] || c.stampA != stamp[c.a] || c.stampB != stamp[c.b]) continue;
    const unsigned a = c.a, b = c.b;
    // Manifold: the ends share exactly the two vertices across the edge.
    const std::vector<unsigned> na = neighbours(a), nb = neighbours(b);
    std::vector<unsigned> shared;
    std::set_intersection(na.begin(), na.end(), nb.begin(), nb.end(), std::back_inserter(shared));
    if (shared.size() != 2) continue;
    const glm::dvec3 target = placed(a, b);
    // Every surviving triangle round either end: not turned, not a sliver.
    bool ok = true;
    for (unsigned v : {a, b})
      for (unsigned t : around[v]) {
        if (!triAlive[t] || !ok) continue;
        const glm::uvec3& T = tri[t];
        const bool hasA = T.x == a || T.y == a || T.z == a, hasB = T.x == b || T.y == b || T.z == b;
        if (hasA && hasB) continue;  // one of the two that vanish
        glm::dvec3 before[3], after[3];
        for (int k = 0; k < 3; ++k) {
          before[k] = p[T[k]];
          after[k] = (T[k] == a || T[k] == b) ? target : p[T[k]];
        }
        const glm::dvec3 n0 = glm::cross(before[1] - before[0], before[2] - before[0]), n1 = glm::cross(after[1] - after[0], after[2] - after[0]);
        if (glm::length(n1) <= 0 || glm::dot(glm::normalize(n0), glm::normalize(n1)) < 0.5 || quality(after[0], after[1], after[2]) < 0.2) ok = false;
      }
    if (!ok) continue;
    // Collapse b into a.
    for (unsigned t : around[b]) {
      if (!triAlive[t]) continue;
      glm::uvec3& T = tri[t];
      if (T.x == a || T.y == a || T.z == a) {
        triAlive[t] = 0;
        continue;
      }
      for (int k = 0; k < 3; ++k)
        if (T[k] == b) T[k] = a;
      around[a].push_back(t);
    }
    around[b].clear();
    vertAlive[b] = 0;
    --alive;
    p[a] = target;
    q[a].add(q[b]);
    around[a].erase(std::remove_if(around[a].begin(), around[a].end(), [&](unsigned t) { return !triAlive[t]; }), around[a].end());
    // Every edge round a's neighbours is queued again, not only a's own
    // (whose cost changed): a collapse refused before may be allowed now that
    // the triangles round it have moved.
    ++stamp[a];
    for (unsigned w : neighbours(a)) {
      ++stamp[w];
      for (unsigned x : neighbours(w)) push(w, x);
    }
  }

  MeshData out;
  std::vector<unsigned> index(V, 0);
  for (unsigned v = 0; v < V; ++v)
    if (vertAlive[v]) index[v] = static_cast<unsigned>(out.positions.size()), out.positions.push_back(glm::vec3(p[v]));
  for (unsigned t = 0; t < tri.size(); ++t)
    if (triAlive[t]) out.triangles.emplace_back(index[tri[t].x], index[tri[t].y], index[tri[t].z]);
  return out;
}

}  // namespace skg
