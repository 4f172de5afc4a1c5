#include "SurfaceNets.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "nodes/common/Parallel.h"

namespace skg {
namespace {

constexpr int kBlock = 8;

struct Grid {
  int nx = 0, ny = 0, nz = 0;  // samples per axis
  glm::dvec3 lo{0.0};
  double h = 1.0;
  std::size_t index(int i, int j, int k) const { return (std::size_t(k) * ny + j) * nx + i; }
  glm::dvec3 at(int i, int j, int k) const { return lo + glm::dvec3(i, j, k) * h; }
};

// Samples of the field near the surface; elsewhere the sign of the nearest block's centre.
std::vector<float> sampleField(const ImplicitField& field, const Grid& g) {
  const int bx = (g.nx + kBlock - 1) / kBlock, by = (g.ny + kBlock - 1) / kBlock, bz = (g.nz + kBlock - 1) / kBlock;
  const std::size_t blocks = std::size_t(bx) * by * bz;
  std::vector<float> centre(blocks);
  std::vector<std::uint8_t> nearSurface(blocks, 0);
  const double reach = 1.5 * std::sqrt(3.0) * 0.5 * kBlock * g.h;
  parallelFor(cv::Range(0, static_cast<int>(blocks)), [&](const cv::Range& r) {
    for (int b = r.start; b < r.end; ++b) {
      const int i = b % bx, j = (b / bx) % by, k = b / (bx * by);
      const double d = field(g.lo + (glm::dvec3(i, j, k) + 0.5) * double(kBlock) * g.h);
      centre[b] = static_cast<float>(d);
      nearSurface[b] = std::abs(d) <= reach;
    }
  });
  // A block's samples are also corners of the cells of the blocks before it:
  // sample exactly wherever a neighbouring block is near the surface.
  std::vector<std::uint8_t> exact(blocks, 0);
  for (int k = 0; k < bz; ++k)
    for (int j = 0; j < by; ++j)
      for (int i = 0; i < bx; ++i) {
        bool any = false;
        for (int dk = -1; dk <= 1 && !any; ++dk)
          for (int dj = -1; dj <= 1 && !any; ++dj)
            for (int di = -1; di <= 1 && !any; ++di) {
              const int a = i + di, b = j + dj, c = k + dk;
              any = a >= 0 && b >= 0 && c >= 0 && a < bx && b < by && c < bz && nearSurface[(std::size_t(c) * by + b) * bx + a];
            }
        exact[(std::size_t(k) * by + j) * bx + i] = any;
      }
  std::vector<float> values(std::size_t(g.nx) * g.ny * g.nz);
  parallelFor(cv::Range(0, g.nz), [&](const cv::Range& r) {
    for (int k = r.start; k < r.end; ++k)
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
          const std::size_t b = (std::size_t(k / kBlock) * by + j / kBlock) * bx + i / kBlock;
          // Far from the surface only the sign matters; keep it off zero.
          values[g.index(i, j, k)] = exact[b] ? static_cast<float>(field(g.at(i, j, k))) : (centre[b] < 0 ? -1.0f : 1.0f);
        }
  });
  return values;
}

}  // namespace

glm::dvec3 fieldGradient(const ImplicitField& field, const glm::dvec3& p, double h) {
  return glm::dvec3(field(p + glm::dvec3(h, 0, 0)) - field(p - glm::dvec3(h, 0, 0)), field(p + glm::dvec3(0, h, 0)) - field(p - glm::dvec3(0, h, 0)),
                    field(p + glm::dvec3(0, 0, h)) - field(p - glm::dvec3(0, 0, h))) /
         (2.0 * h);
}

glm::dvec3 projectOntoZeroLevel(const ImplicitField& field, glm::dvec3 p, int steps, double h, double maxStep) {
  for (int s = 0; s < steps; ++s) {
    const glm::dvec3 grad = fieldGradient(field, p, h);
    const double g2 = glm::dot(grad, grad);
    if (g2 < 1e-12) break;
    glm::dvec3 step = grad * (field(p) / g2);
    const double len = glm::length(step);
    if (len > maxStep) step *= maxStep / len;
    p -= step;
  }
  return p;
}

MeshData meshImplicitSurface(const ImplicitField& field, const SurfaceNetOptions& o) {
  const glm::dvec3 extent = o.hi - o.lo;
  if (!(o.cell > 0) || !(extent.x > 0 && extent.y > 0 && extent.z > 0))
    throw std::invalid_argument("surface net: the box must have a positive size and the cell a positive spacing");
  const glm::dvec3 n = glm::ceil(extent / o.cell) + 1.0;
  if (n.x * n.y * n.z > 2147483647.0) throw std::invalid_argument("surface net: the grid would exceed 2^31 samples");
  Grid g;
  g.nx = static_cast<int>(n.x), g.ny = static_cast<int>(n.y), g.nz = static_cast<int>(n.z);
  g.lo = o.lo;
  g.h = o.cell;
  const std::vector<float> f = sampleField(field, g);
  auto inside = [&](int i, int j, int k) { return f[g.index(i, j, k)] < 0.0f; };

  // One vertex per cell the surface crosses: the mean of its edges' crossings.
  MeshData m;
  std::vector<int> cellVertex(std::size_t(g.nx) * g.ny * g.nz, -1);  // indexed by the cell's lowest corner
  static constexpr std::array<std::array<int, 6>, 12> kEdges = {{{0, 0, 0, 1, 0, 0}, {0, 1, 0, 1, 1, 0}, {0, 0, 1, 1, 0, 1}, {0, 1, 1, 1, 1, 1},
                                                                 {0, 0, 0, 0, 1, 0}, {1, 0, 0, 1, 1, 0}, {0, 0, 1, 0, 1, 1}, {1, 0, 1, 1, 1, 1},
                                                                 {0, 0, 0, 0, 0, 1}, {1, 0, 0, 1, 0, 1}, {0, 1, 0, 0, 1, 1}, {1, 1, 0, 1, 1, 1}}};
  for (int k = 0; k + 1 < g.nz; ++k)
    for (int j = 0; j + 1 < g.ny; ++j)
      for (int i = 0; i + 1 < g.nx; ++i) {
        glm::dvec3 sum(0.0);
        int crossings = 0;
        for (const auto& e : kEdges) {
          const float a = f[g.index(i + e[0], j + e[1], k + e[2])], b = f[g.index(i + e[3], j + e[4], k + e[5])];
          if ((a < 0.0f) == (b < 0.0f)) continue;
          const double t = std::clamp(double(a) / (double(a) - double(b)), 0.0, 1.0);
          sum += glm::mix(g.at(i + e[0], j + e[1], k + e[2]), g.at(i + e[3], j + e[4], k + e[5]), t);
          ++crossings;
        }
        if (crossings == 0) continue;
        cellVertex[g.index(i, j, k)] = static_cast<int>(m.positions.size());
        m.positions.push_back(glm::vec3(sum / double(crossings)));
      }

  // Newton steps onto the zero level, each at most one cell long, and the gradient's normal.
  m.normals.resize(m.positions.size());
  parallelFor(cv::Range(0, static_cast<int>(m.positions.size())), [&](const cv::Range& r) {
    const double e = 0.05 * o.cell;
    for (int v = r.start; v < r.end; ++v) {
      const glm::dvec3 p = projectOntoZeroLevel(field, glm::dvec3(m.positions[v]), o.projectionSteps, e, o.cell);
      const glm::dvec3 grad = fieldGradient(field, p, e);
      m.positions[v] = glm::vec3(p);
      m.normals[v] = glm::length(grad) > 1e-12 ? glm::vec3(glm::normalize(grad)) : glm::vec3(0, 0, 1);
    }
  });

  // A quad per sign-changing grid edge, from the four cells around it, facing outside.
  auto quad = [&](int a, int b, int c, int d, bool flip) {
    if (a < 0 || b < 0 || c < 0 || d < 0) return;
    if (flip) std::swap(b, d);
    const glm::vec3 pa = m.positions[a], pb = m.positions[b], pc = m.positions[c], pd = m.positions[d];
    if (glm::dot(pa - pc, pa - pc) <= glm::dot(pb - pd, pb - pd)) {
      m.triangles.emplace_back(a, b, c);
      m.triangles.emplace_back(a, c, d);
    } else {
      m.triangles.emplace_back(a, b, d);
      m.triangles.emplace_back(b, c, d);
    }
  };
  auto cv = [&](int i, int j, int k) { return cellVertex[g.index(i, j, k)]; };
  for (int k = 1; k + 1 < g.nz; ++k)
    for (int j = 1; j + 1 < g.ny; ++j)
      for (int i = 1; i + 1 < g.nx; ++i) {
        const bool here = inside(i, j, k);
        // The edge along +x: cells around it in the (y, z) plane, counter-clockwise seen from +x.
        if (here != inside(i + 1, j, k)) quad(cv(i, j - 1, k - 1), cv(i, j, k - 1), cv(i, j, k), cv(i, j - 1, k), !here);
        if (here != inside(i, j + 1, k)) quad(cv(i - 1, j, k - 1), cv(i - 1, j, k), cv(i, j, k), cv(i, j, k - 1), !here);
        if (here != inside(i, j, k + 1)) quad(cv(i - 1, j - 1, k), cv(i, j - 1, k), cv(i, j, k), cv(i - 1, j, k), !here);
      }
  return m;
}

}  // namespace skg
