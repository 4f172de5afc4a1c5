#include "ConformalMap.h"

#include "MeshTopology.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>
#include <utility>

namespace skg {
namespace {

// One triangle's rows of the system: r1 = sum cx u - cy v, r2 = sum cy u + cx v
// (the Cauchy-Riemann residuals times sqrt(area)).
struct TriangleRows {
  unsigned vertex[3];
  double cx[3], cy[3];
};

std::vector<TriangleRows> buildRows(const std::vector<glm::dvec3>& p, const std::vector<glm::uvec3>& triangles) {
  std::vector<TriangleRows> rows;
  rows.reserve(triangles.size());
  for (const glm::uvec3& t : triangles) {
    const glm::dvec3 e = p[t.y] - p[t.x], f = p[t.z] - p[t.x];
    const glm::dvec3 n = glm::cross(e, f);
    const double twiceArea = glm::length(n), le = glm::length(e);
    if (twiceArea < 1e-20 || le < 1e-20) continue;  // a collapsed triangle constrains nothing
    const glm::dvec3 e1 = e / le, e2 = glm::cross(n / twiceArea, e1);
    const glm::dvec2 q[3] = {{0, 0}, {le, 0}, {glm::dot(f, e1), glm::dot(f, e2)}};
    TriangleRows r{{t.x, t.y, t.z}, {}, {}};
    const double w = std::sqrt(0.5 * twiceArea);
    for (int k = 0; k < 3; ++k) {
      // The gradient of vertex k's hat function: the opposite edge turned a quarter, over twice the area.
      const glm::dvec2 edge = q[(k + 2) % 3] - q[(k + 1) % 3];
      r.cx[k] = w * -edge.y / twiceArea;
      r.cy[k] = w * edge.x / twiceArea;
    }
    rows.push_back(r);
  }
  return rows;
}

// The normal equations' matrix A^T A over the unknowns (u then v), as rows of
// (column, value).
struct NormalMatrix {
  std::vector<std::size_t> start;  // per row, into column/value; one more at the end
  std::vector<unsigned> column;
  std::vector<double> value;
};

NormalMatrix normalMatrix(const std::vector<TriangleRows>& rows, std::size_t n) {
  std::vector<std::vector<std::pair<unsigned, double>>> entries(2 * n);
  for (const TriangleRows& r : rows) {
    unsigned index[6];
    double a1[6], a2[6];  // the triangle's two rows of A over its six unknowns
    for (int k = 0; k < 3; ++k) {
      index[k] = r.vertex[k], index[3 + k] = static_cast<unsigned>(n + r.vertex[k]);
      a1[k] = r.cx[k], a1[3 + k] = -r.cy[k];
      a2[k] = r.cy[k], a2[3 + k] = r.cx[k];
    }
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) entries[index[i]].emplace_back(index[j], a1[i] * a1[j] + a2[i] * a2[j]);
  }
  NormalMatrix m;
  m.start.push_back(0);
  for (auto& row : entries) {
    std::sort(row.begin(), row.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (i > 0 && row[i].first == row[i - 1].first) {
        m.value.back() += row[i].second;
        continue;
      }
      m.column.push_back(row[i].first);
      m.value.push_back(row[i].second);
    }
    m.start.push_back(m.column.size());
  }
  return m;
}

// out = A^T A x, pinned rows zeroed.
void multiply(const NormalMatrix& m, const std::vector<double>& x, const std::vector<char>& pinnedRow, std::vector<double>& out) {
  for (std::size_t i = 0; i < out.size(); ++i) {
    double s = 0;
    if (!pinnedRow[i])
      for (std::size_t k = m.start[i]; k < m.start[i + 1]; ++k) s += m.value[k] * x[m.column[k]];
    out[i] = s;
  }
}

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

// A coarser version of the patch for the multilevel start: vertices clustered
// by a 3D grid of `cell`, a cluster being the vertices of one grid cell that
// the patch's edges connect (so the two sides of a seam never merge).
struct CoarsePatch {
  std::vector<glm::dvec3> positions;
  std::vector<glm::uvec3> triangles;
  std::vector<int> clusterOf;  // per fine vertex; -1 for unused vertices
};

CoarsePatch coarsen(const std::vector<glm::dvec3>& p, const std::vector<glm::uvec3>& triangles, const std::vector<char>& used, double cell) {
  const std::size_t n = p.size();
  auto cellKey = [&](const glm::dvec3& q) {
    const glm::dvec3 c = glm::floor(q / cell);
    return (std::uint64_t(std::int64_t(c.x) & 0x1fffff) << 42) | (std::uint64_t(std::int64_t(c.y) & 0x1fffff) << 21) | std::uint64_t(std::int64_t(c.z) & 0x1fffff);
  };
  std::vector<std::uint64_t> key(n);
  for (std::size_t i = 0; i < n; ++i) key[i] = cellKey(p[i]);
  DisjointSets cells(n);
  auto find = [&](std::size_t a) { return cells.find(a); };
  for (const glm::uvec3& t : triangles)
    for (int k = 0; k < 3; ++k)
      if (key[t[k]] == key[t[(k + 1) % 3]]) cells.join(t[k], t[(k + 1) % 3]);
  CoarsePatch c;
  c.clusterOf.assign(n, -1);
  std::vector<int> clusterOfRoot(n, -1);
  std::vector<int> members;
  for (std::size_t i = 0; i < n; ++i) {
    if (!used[i]) continue;
    const std::size_t r = find(i);
    if (clusterOfRoot[r] < 0) {
      clusterOfRoot[r] = static_cast<int>(c.positions.size());
      c.positions.push_back(glm::dvec3(0.0));
      members.push_back(0);
    }
    c.clusterOf[i] = clusterOfRoot[r];
    c.positions[c.clusterOf[i]] += p[i];
    ++members[c.clusterOf[i]];
  }
  for (std::size_t k = 0; k < c.positions.size(); ++k) c.positions[k] /= double(members[k]);
  std::unordered_map<std::uint64_t, char> seen;
  for (const glm::uvec3& t : triangles) {
    const int a = c.clusterOf[t.x], b = c.clusterOf[t.y], d = c.clusterOf[t.z];
    if (a == b || b == d || a == d) continue;
    int s[3] = {a, b, d};
    std::sort(s, s + 3);
    const std::uint64_t k = (std::uint64_t(s[0]) << 42) | (std::uint64_t(s[1]) << 21) | std::uint64_t(s[2]);
    if (seen.emplace(k, 1).second) c.triangles.emplace_back(a, b, d);
  }
  return c;
}

// The fine start from the coarse map: each vertex at its cluster's UV plus
// the cluster's least-squares linear map (3D to UV, from its neighbouring
// clusters) applied to the vertex's offset from the cluster's centre.
std::vector<glm::dvec2> prolong(const CoarsePatch& c, const std::vector<glm::dvec2>& coarseUv, const std::vector<glm::dvec3>& p) {
  const std::size_t m = c.positions.size();
  std::vector<glm::dmat3> gram(m, glm::dmat3(0.0));
  std::vector<glm::dvec3> bu(m, glm::dvec3(0.0)), bv(m, glm::dvec3(0.0));
  for (const glm::uvec3& t : c.triangles)
    for (int k = 0; k < 3; ++k)
      for (int j = 1; j <= 2; ++j) {
        const unsigned a = t[k], b = t[(k + j) % 3];
        const glm::dvec3 d = c.positions[b] - c.positions[a];
        const glm::dvec2 e = coarseUv[b] - coarseUv[a];
        gram[a] += glm::outerProduct(d, d);
        bu[a] += d * e.x;
        bv[a] += d * e.y;
      }
  std::vector<glm::dvec3> ju(m, glm::dvec3(0.0)), jv(m, glm::dvec3(0.0));
  for (std::size_t k = 0; k < m; ++k) {
    // Regularised: the clusters around one lie near a plane, so the Gram matrix is nearly singular across it.
    const double trace = gram[k][0][0] + gram[k][1][1] + gram[k][2][2];
    if (!(trace > 0)) continue;
    const glm::dmat3 g = gram[k] + glm::dmat3(1e-3 * trace);
    const glm::dmat3 inv = glm::inverse(g);
    ju[k] = inv * bu[k], jv[k] = inv * bv[k];
  }
  std::vector<glm::dvec2> out(p.size(), glm::dvec2(0.0));
  for (std::size_t i = 0; i < p.size(); ++i) {
    const int k = c.clusterOf[i];
    if (k < 0) continue;
    const glm::dvec3 d = p[i] - c.positions[k];
    out[i] = coarseUv[k] + glm::dvec2(glm::dot(ju[k], d), glm::dot(jv[k], d));
  }
  return out;
}

constexpr std::size_t kCoarsenAbove = 2000;  // vertices: smaller patches are solved directly

}  // namespace

ConformalMapResult conformalMap(const std::vector<glm::dvec3>& positions, const std::vector<glm::uvec3>& triangles,
                                const std::vector<glm::dvec2>& initial, const ConformalMapOptions& options) {
  const std::size_t n = positions.size();
  if (!initial.empty() && initial.size() != n) throw std::invalid_argument("conformal map: the initial guess needs one UV per vertex");
  const std::vector<TriangleRows> rows = buildRows(positions, triangles);
  if (rows.empty()) throw std::invalid_argument("conformal map: the patch has no triangle of positive area");
  std::vector<char> used(n, 0);
  for (const TriangleRows& r : rows)
    for (unsigned v : r.vertex) used[v] = 1;

  // Pins: the pair of used vertices furthest apart (two sweeps from any vertex), unless given.
  auto furthestFrom = [&](std::size_t from) {
    std::size_t best = from;
    double d = -1;
    for (std::size_t i = 0; i < n; ++i)
      if (used[i] && glm::distance(positions[i], positions[from]) > d) d = glm::distance(positions[i], positions[from]), best = i;
    return best;
  };
  std::size_t first = 0;
  while (!used[first]) ++first;
  std::size_t pinA = furthestFrom(first), pinB = furthestFrom(pinA);
  if (options.pinA >= 0 || options.pinB >= 0) {
    if (options.pinA < 0 || options.pinB < 0 || options.pinA == options.pinB || std::size_t(options.pinA) >= n || std::size_t(options.pinB) >= n ||
        !used[options.pinA] || !used[options.pinB])
      throw std::invalid_argument("conformal map: the pins must be two different vertices of the patch");
    pinA = std::size_t(options.pinA), pinB = std::size_t(options.pinB);
  }
  std::vector<glm::dvec2> start = initial;
  if (start.empty()) {
    start.assign(n, glm::dvec2(0.0));
    start[pinB] = glm::dvec2(glm::distance(positions[pinA], positions[pinB]), 0.0);
  }

  ConformalMapResult out;
  // Multilevel start: solve a patch with about a ninth of the vertices (its
  // pins the clusters of these), and begin from that map brought back here.
  // Conjugate gradients then only have the fine detail left to resolve: the
  // map's broad shape is what converges slowest.
  const std::size_t usedCount = static_cast<std::size_t>(std::count(used.begin(), used.end(), char(1)));
  if (usedCount > kCoarsenAbove) {
    double edge = 0;
    for (const TriangleRows& r : rows) edge += glm::distance(positions[r.vertex[0]], positions[r.vertex[1]]);
    const CoarsePatch coarse = coarsen(positions, triangles, used, 3.0 * edge / double(rows.size()));
    const int ca = coarse.clusterOf[pinA], cb = coarse.clusterOf[pinB];
    bool pinsUsed[2] = {false, false};  // the coarse pins must be corners of coarse triangles
    for (const glm::uvec3& t : coarse.triangles)
      for (int k = 0; k < 3; ++k) pinsUsed[0] |= int(t[k]) == ca, pinsUsed[1] |= int(t[k]) == cb;
    if (coarse.positions.size() * 2 < usedCount && pinsUsed[0] && pinsUsed[1] && ca != cb) {
      std::vector<glm::dvec2> coarseStart(coarse.positions.size(), glm::dvec2(0.0));
      std::vector<int> count(coarse.positions.size(), 0);
      for (std::size_t i = 0; i < n; ++i)
        if (coarse.clusterOf[i] >= 0) coarseStart[coarse.clusterOf[i]] += start[i], ++count[coarse.clusterOf[i]];
      for (std::size_t k = 0; k < coarseStart.size(); ++k) coarseStart[k] /= double(std::max(count[k], 1));
      ConformalMapOptions coarseOptions = options;
      coarseOptions.pinA = ca, coarseOptions.pinB = cb;
      const ConformalMapResult c = conformalMap(coarse.positions, coarse.triangles, coarseStart, coarseOptions);
      out.iterations += c.iterations;
      const std::vector<glm::dvec2> fine = prolong(coarse, c.uv, positions);
      for (std::size_t i = 0; i < n; ++i)
        if (used[i]) start[i] = fine[i];
    }
  }

  std::vector<char> pinned(n, 0);
  pinned[pinA] = pinned[pinB] = 1;
  for (std::size_t i = 0; i < n; ++i) pinned[i] |= !used[i];  // unused vertices stay where they are
  std::vector<double> x(2 * n, 0.0);
  for (std::size_t i = 0; i < n; ++i) x[i] = start[i].x, x[n + i] = start[i].y;

  const NormalMatrix matrix = normalMatrix(rows, n);
  std::vector<char> pinnedRow(2 * n);
  for (std::size_t i = 0; i < n; ++i) pinnedRow[i] = pinnedRow[n + i] = pinned[i];
  // Jacobi preconditioner: the normal equations' diagonal.
  std::vector<double> diag(2 * n, 0.0);
  for (std::size_t i = 0; i < 2 * n; ++i)
    for (std::size_t k = matrix.start[i]; k < matrix.start[i + 1]; ++k)
      if (matrix.column[k] == i && matrix.value[k] > 0 && !pinnedRow[i]) diag[i] = 1.0 / matrix.value[k];

  // Conjugate gradients on A^T A y = -A^T A x0 restricted to the free
  // unknowns, x = x0 + y, from the start (y = 0).
  std::vector<double> r(2 * n), z(2 * n), d(2 * n), q(2 * n);
  multiply(matrix, x, pinnedRow, r);
  for (double& v : r) v = -v;
  // "Relative" to the right-hand side of a solve from zero free unknowns.
  std::vector<double> pinsOnly(2 * n, 0.0), b(2 * n);
  for (std::size_t i = 0; i < n; ++i)
    if (pinned[i]) pinsOnly[i] = x[i], pinsOnly[n + i] = x[n + i];
  multiply(matrix, pinsOnly, pinnedRow, b);
  const double reference = std::max(std::sqrt(dot(b, b)), 1e-300);
  for (std::size_t i = 0; i < 2 * n; ++i) z[i] = diag[i] * r[i];
  d = z;
  double rz = dot(r, z);
  int it = 0;
  for (; it < options.maxIterations; ++it) {
    if (std::sqrt(dot(r, r)) <= options.tolerance * reference) break;
    multiply(matrix, d, pinnedRow, q);
    const double dq = dot(d, q);
    if (!(dq > 0)) break;
    const double alpha = rz / dq;
    for (std::size_t i = 0; i < 2 * n; ++i) {
      x[i] += alpha * d[i];
      r[i] -= alpha * q[i];
      z[i] = diag[i] * r[i];
    }
    const double rzNext = dot(r, z), beta = rzNext / rz;
    rz = rzNext;
    for (std::size_t i = 0; i < 2 * n; ++i) d[i] = z[i] + beta * d[i];
  }
  out.iterations += it;
  out.residual = std::sqrt(dot(r, r)) / reference;
  out.uv.resize(n);
  for (std::size_t i = 0; i < n; ++i) out.uv[i] = glm::dvec2(x[i], x[n + i]);
  return out;
}

}  // namespace skg
