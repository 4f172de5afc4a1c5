#include "UvAtlas.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

#include "ConformalMap.h"
#include "MeshTopology.h"

namespace skg {
namespace {

struct Island {
  int chart = 0;
  std::vector<std::size_t> triangles;
  std::vector<unsigned> vertices;  // output vertex indices
  glm::dvec2 lo{0.0}, hi{0.0};     // bounding box of its UV, metres
  glm::dvec2 placed{0.0};          // lower-left corner in texels
  bool turned = false;             // a quarter turn counter-clockwise
};

// Skyline packing (bottom-left): islands in `order`, chart 0's upright, the
// others turned a quarter where that places them lower, each at the position
// whose top is lowest, at `scale` texels per metre. Whether everything fits.
bool skyline(std::vector<Island>& islands, const std::vector<std::size_t>& order, const std::vector<AtlasChart>& charts, double scale,
             const AtlasOptions& o) {
  struct Segment {
    double x, width, y;
  };
  const double gap = o.gap, W = o.map.width, H = o.map.height;
  std::vector<Segment> sky{{gap, W - gap, gap}};
  for (std::size_t k : order) {
    Island& island = islands[k];
    const glm::dvec2 size = (island.hi - island.lo) * scale * std::sqrt(charts[island.chart].density);
    double bestTop = INFINITY, bestX = 0, bestY = 0;
    bool bestTurned = false;
    for (int turned = 0; turned < (island.chart == 0 ? 1 : 2); ++turned) {
      const double w = (turned ? size.y : size.x) + gap, h = (turned ? size.x : size.y) + gap;
      for (std::size_t i = 0; i < sky.size(); ++i) {
        const double x = sky[i].x;
        if (x + w > W) break;
        double y = 0;
        for (std::size_t j = i; j < sky.size() && sky[j].x < x + w; ++j) y = std::max(y, sky[j].y);
        if (y + h > H) continue;
        if (y + h < bestTop || (y + h == bestTop && x < bestX)) bestTop = y + h, bestX = x, bestY = y, bestTurned = turned;
      }
    }
    if (!std::isfinite(bestTop)) return false;
    island.placed = glm::dvec2(bestX, bestY);
    island.turned = bestTurned;
    const double w = (bestTurned ? size.y : size.x) + gap;
    // The skyline under the island rises to its top.
    std::vector<Segment> next;
    bool inserted = false;
    for (const Segment& s : sky) {
      if (s.x < bestX) next.push_back({s.x, std::min(s.x + s.width, bestX) - s.x, s.y});
      if (!inserted && s.x + s.width > bestX) next.push_back({bestX, w, bestTop}), inserted = true;
      if (s.x + s.width > bestX + w) {
        const double a = std::max(s.x, bestX + w);
        next.push_back({a, s.x + s.width - a, s.y});
      }
    }
    sky.swap(next);
  }
  return true;
}

// Chart 0's islands first, then the rest by decreasing area.
bool pack(std::vector<Island>& islands, const std::vector<AtlasChart>& charts, double scale, const AtlasOptions& o) {
  std::vector<std::size_t> order(islands.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  auto area = [&](const Island& i) { return (i.hi.x - i.lo.x) * (i.hi.y - i.lo.y) * charts[i.chart].density; };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if ((islands[a].chart == 0) != (islands[b].chart == 0)) return islands[a].chart == 0;
    return area(islands[a]) > area(islands[b]);
  });
  return skyline(islands, order, charts, scale, o);
}

}  // namespace

AtlasResult buildUvAtlas(const MeshData& mesh, const std::vector<int>& chartOf, const std::vector<AtlasChart>& charts,
                         const std::function<bool(std::size_t, std::size_t)>& seam, const AtlasOptions& o) {
  const std::size_t T = mesh.triangles.size();
  if (chartOf.size() != T) throw std::invalid_argument("UV atlas: one chart per triangle is needed");
  for (int c : chartOf)
    if (c < 0 || c >= int(charts.size())) throw std::invalid_argument("UV atlas: a triangle's chart is out of range");

  // Edges and the triangles on them; triangles join across an edge unless it is a seam.
  const auto edges = trianglesByEdge(mesh.triangles);
  auto corner = [&](std::size_t t, int k) { return mesh.triangles[t][k]; };
  auto joined = [&](std::size_t a, std::size_t b) { return chartOf[a] == chartOf[b] && !(seam && seam(a, b)); };
  DisjointSets islandSets(T);
  for (const auto& [key, tris] : edges)
    if (tris.size() == 2 && joined(tris[0], tris[1])) islandSets.join(tris[0], tris[1]);

  // A vertex gets one copy per fan of its triangles connected through joined edges.
  std::vector<std::vector<std::size_t>> around(mesh.positions.size());
  for (std::size_t t = 0; t < T; ++t)
    for (int k = 0; k < 3; ++k) around[corner(t, k)].push_back(t);
  AtlasResult out;
  out.mesh.triangles = mesh.triangles;
  for (unsigned v = 0; v < around.size(); ++v) {
    const auto& fan = around[v];
    std::vector<std::size_t> group(fan.size());
    std::iota(group.begin(), group.end(), std::size_t(0));
    auto root = [&](std::size_t a) {
      while (group[a] != a) a = group[a];
      return a;
    };
    for (std::size_t i = 0; i < fan.size(); ++i)
      for (std::size_t j = i + 1; j < fan.size(); ++j) {
        if (!joined(fan[i], fan[j])) continue;
        int shared = 0;
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) shared += corner(fan[i], a) == corner(fan[j], b);
        if (shared < 2) continue;
        const std::size_t ri = root(i), rj = root(j);
        if (ri != rj) group[std::max(ri, rj)] = std::min(ri, rj);
      }
    std::vector<int> copyOf(fan.size(), -1);
    for (std::size_t i = 0; i < fan.size(); ++i) {
      const std::size_t r = root(i);
      if (copyOf[r] < 0) {
        copyOf[r] = static_cast<int>(out.mesh.positions.size());
        out.mesh.positions.push_back(mesh.positions[v]);
        out.mesh.normals.push_back(mesh.normals[v]);
        out.sourceVertex.push_back(v);
      }
      glm::uvec3& tri = out.mesh.triangles[fan[i]];
      for (int k = 0; k < 3; ++k)
        if (mesh.triangles[fan[i]][k] == v) tri[k] = static_cast<unsigned>(copyOf[r]);
    }
  }
  out.mesh.uvs.assign(out.mesh.positions.size(), glm::vec2(0.0f));

  // Islands in the order of their first triangle.
  std::vector<Island> islands;
  std::unordered_map<std::size_t, int> islandOfRoot;
  out.triangleChart = chartOf;
  out.triangleIsland.resize(T);
  for (std::size_t t = 0; t < T; ++t) {
    const std::size_t r = islandSets.find(t);
    auto it = islandOfRoot.find(r);
    if (it == islandOfRoot.end()) {
      it = islandOfRoot.emplace(r, static_cast<int>(islands.size())).first;
      islands.push_back(Island{chartOf[t], {}, {}, {}, {}, {}, false});
    }
    islands[it->second].triangles.push_back(t);
    out.triangleIsland[t] = it->second;
  }
  out.islands = static_cast<int>(islands.size());

  // Flatten each island, turn it to its guess's orientation, scale it to its surface area.
  std::vector<glm::dvec2> uvMetres(out.mesh.positions.size());
  for (Island& island : islands) {
    std::unordered_map<unsigned, unsigned> local;
    std::vector<glm::dvec3> p;
    std::vector<glm::dvec2> guess;
    std::vector<glm::uvec3> tris;
    for (std::size_t t : island.triangles) {
      glm::uvec3 lt;
      for (int k = 0; k < 3; ++k) {
        const unsigned v = out.mesh.triangles[t][k];
        auto [it, fresh] = local.emplace(v, static_cast<unsigned>(p.size()));
        if (fresh) {
          island.vertices.push_back(v);
          p.emplace_back(out.mesh.positions[v]);
          guess.push_back(charts[island.chart].guess ? charts[island.chart].guess(p.back()) : glm::dvec2(p.back().x, p.back().y));
        }
        lt[k] = it->second;
      }
      tris.push_back(lt);
    }
    ConformalMapOptions options;
    options.tolerance = o.conformalTolerance;
    const std::vector<glm::dvec3>& pins = charts[island.chart].pins;
    if (pins.size() == 2) {
      auto nearest = [&](const glm::dvec3& q) {
        int best = 0;
        for (std::size_t i = 1; i < p.size(); ++i)
          if (glm::distance(p[i], q) < glm::distance(p[best], q)) best = static_cast<int>(i);
        return best;
      };
      options.pinA = nearest(pins[0]), options.pinB = nearest(pins[1]);
      if (options.pinA == options.pinB) options.pinA = options.pinB = -1;
    }
    const ConformalMapResult map = conformalMap(p, tris, guess, options);
    out.conformalIterations += map.iterations;
    glm::dvec2 cu(0.0), cg(0.0);
    for (std::size_t i = 0; i < p.size(); ++i) cu += map.uv[i], cg += guess[i];
    cu /= double(p.size()), cg /= double(p.size());
    double sdot = 0, scross = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const glm::dvec2 a = map.uv[i] - cu, b = guess[i] - cg;
      sdot += a.x * b.x + a.y * b.y;
      scross += a.x * b.y - a.y * b.x;
    }
    const double angle = std::atan2(scross, sdot), c = std::cos(angle), s = std::sin(angle);
    double area3 = 0, areaUv = 0;
    std::vector<glm::dvec2> uv(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
      const glm::dvec2 a = map.uv[i] - cu;
      uv[i] = glm::dvec2(c * a.x - s * a.y, s * a.x + c * a.y);
    }
    for (const glm::uvec3& t : tris) {
      area3 += 0.5 * glm::length(glm::cross(p[t.y] - p[t.x], p[t.z] - p[t.x]));
      const glm::dvec2 e = uv[t.y] - uv[t.x], f = uv[t.z] - uv[t.x];
      areaUv += 0.5 * (e.x * f.y - e.y * f.x);
    }
    if (!(areaUv > 0)) throw std::logic_error("UV atlas: an island flattened mirrored or collapsed");
    const double k = std::sqrt(area3 / areaUv);
    island.lo = glm::dvec2(INFINITY), island.hi = glm::dvec2(-INFINITY);
    for (std::size_t i = 0; i < p.size(); ++i) {
      uv[i] *= k;
      uvMetres[island.vertices[i]] = uv[i];
      island.lo = glm::min(island.lo, uv[i]), island.hi = glm::max(island.hi, uv[i]);
    }
  }

  // The largest common scale at which the islands fit.
  double area = 0;
  for (const Island& i : islands) area += (i.hi.x - i.lo.x) * (i.hi.y - i.lo.y) * charts[i.chart].density;
  double lo = 0, hi = std::sqrt(double(o.map.area()) / std::max(area, 1e-12));
  if (!pack(islands, charts, lo + 1e-9, o)) throw std::invalid_argument("UV atlas: the islands cannot fit the map");
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (pack(islands, charts, mid, o) ? lo : hi) = mid;
  }
  pack(islands, charts, lo, o);
  out.texelsPerMetre = lo;
  for (const Island& i : islands) {
    const double s = lo * std::sqrt(charts[i.chart].density);
    for (unsigned v : i.vertices) {
      glm::dvec2 local = uvMetres[v] - i.lo;
      if (i.turned) local = glm::dvec2(i.hi.y - i.lo.y - local.y, local.x);
      const glm::dvec2 t = i.placed + local * s;
      out.mesh.uvs[v] = glm::vec2(float(t.x / o.map.width), float(t.y / o.map.height));
    }
  }
  return out;
}

}  // namespace skg
