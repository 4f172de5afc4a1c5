#include "DefaultHead.h"

#include <cmath>
#include <array>
#include <map>
#include <tuple>
#include <mutex>
#include <utility>

#include "Decimate.h"
#include "HeadShape.h"
#include "MeshTopology.h"
#include "SurfaceNets.h"
#include "UvAtlas.h"

namespace skg {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kAxisZ = -0.012;  // the head's vertical axis, for azimuths

double azimuthDeg(const glm::dvec3& p) { return std::atan2(p.x, p.z - kAxisZ) * 180.0 / kPi; }

HeadChart chartOf(const glm::dvec3& centroid) {
  switch (headField(centroid).part) {
    case HeadPart::EarLeft: return HeadChart::EarLeft;
    case HeadPart::EarRight: return HeadChart::EarRight;
    case HeadPart::Neck: return HeadChart::Neck;
    case HeadPart::Cap: return HeadChart::Cap;
    case HeadPart::Head: break;
  }
  return std::abs(azimuthDeg(centroid)) <= kFaceSeamAzimuth && centroid.y <= kFaceTopY ? HeadChart::Face : HeadChart::Back;
}

// Charts follow the grid's staircase where a part boundary crosses it: a few
// rounds of majority votes among each triangle's three neighbours straighten
// the seams and absorb stray triangles.
void smoothCharts(const MeshData& m, std::vector<int>& chart) {
  const auto edges = trianglesByEdge(m.triangles);
  std::vector<std::array<std::size_t, 3>> neighbour(m.triangles.size());
  std::vector<int> count(m.triangles.size(), 0);
  for (const auto& [key, tris] : edges)
    if (tris.size() == 2)
      for (int s = 0; s < 2; ++s)
        if (count[tris[s]] < 3) neighbour[tris[s]][count[tris[s]]++] = tris[1 - s];
  for (int round = 0; round < 4; ++round) {
    std::vector<int> next = chart;
    for (std::size_t t = 0; t < chart.size(); ++t) {
      if (count[t] < 3) continue;
      const int a = chart[neighbour[t][0]], b = chart[neighbour[t][1]], c = chart[neighbour[t][2]];
      if (a == b || a == c) next[t] = a;
      else if (b == c) next[t] = b;
    }
    chart.swap(next);
  }
  // Pieces of a chart cut off from the rest of it (a few triangles where
  // three parts meet) join the chart around them.
  DisjointSets pieces(chart.size());
  auto find = [&](std::size_t a) { return pieces.find(a); };
  for (std::size_t t = 0; t < chart.size(); ++t)
    for (int k = 0; k < count[t]; ++k)
      if (chart[neighbour[t][k]] == chart[t]) pieces.join(t, neighbour[t][k]);
  std::vector<int> size(chart.size(), 0);
  for (std::size_t t = 0; t < chart.size(); ++t) ++size[find(t)];
  constexpr int kSmallestPiece = 200;  // triangles
  std::vector<int> next = chart;
  for (std::size_t t = 0; t < chart.size(); ++t) {
    if (size[find(t)] >= kSmallestPiece) continue;
    for (int k = 0; k < count[t]; ++k)
      if (size[find(neighbour[t][k])] >= kSmallestPiece) next[t] = chart[neighbour[t][k]];
  }
  // Spread into the rest of each small piece from its rim.
  for (int round = 0; round < kSmallestPiece; ++round) {
    bool changed = false;
    for (std::size_t t = 0; t < chart.size(); ++t) {
      if (size[find(t)] >= kSmallestPiece || next[t] != chart[t]) continue;
      for (int k = 0; k < count[t]; ++k)
        if (next[neighbour[t][k]] != chart[neighbour[t][k]]) {
          next[t] = next[neighbour[t][k]];
          changed = true;
          break;
        }
    }
    if (!changed) break;
  }
  chart.swap(next);
}

// Vertex normals: the field's gradient, except where it disagrees with a
// triangle around the vertex (in the tightest creases): there the unit
// normals of the triangles it disagrees with are added until it agrees with
// all of them (a renderer would otherwise shade those triangles from behind).
void agreeNormalsWithTriangles(MeshData& m) {
  std::vector<glm::dvec3> unitNormal(m.triangles.size());
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const glm::uvec3& tri = m.triangles[t];
    const glm::dvec3 fn = glm::cross(glm::dvec3(m.positions[tri.y] - m.positions[tri.x]), glm::dvec3(m.positions[tri.z] - m.positions[tri.x]));
    unitNormal[t] = glm::length(fn) > 0 ? glm::normalize(fn) : glm::dvec3(0.0);
  }
  for (int round = 0; round < 16; ++round) {
    std::vector<glm::dvec3> push(m.positions.size(), glm::dvec3(0.0));
    bool any = false;
    for (std::size_t t = 0; t < m.triangles.size(); ++t)
      for (int k = 0; k < 3; ++k) {
        const unsigned v = m.triangles[t][k];
        if (glm::dot(unitNormal[t], glm::dvec3(m.normals[v])) <= 0.02) push[v] += unitNormal[t], any = true;
      }
    if (!any) break;
    for (std::size_t v = 0; v < m.positions.size(); ++v)
      if (glm::length(push[v]) > 0) m.normals[v] = glm::vec3(glm::normalize(glm::dvec3(m.normals[v]) + push[v]));
  }
}

DefaultHead buildHead(const HeadOptions& o) {
  SurfaceNetOptions net;
  headBounds(net.lo, net.hi);
  net.cell = o.cellMm * 1e-3;
  // Samples symmetric about x = 0 (x = 0 a cell's centre), so the mesh is its own mirror image.
  net.hi.x = (std::ceil(net.hi.x / net.cell) + 0.5) * net.cell;
  net.lo.x = -net.hi.x;
  // Meshed finely enough for the thinnest creases, then simplified where the
  // surface is flat (most of it), each collapsed vertex pulled back onto it.
  auto onSurface = [](const glm::dvec3& q) { return projectOntoZeroLevel(headDistance, q, 4, 2e-4, INFINITY); };
  MeshData surface = meshImplicitSurface(headDistance, net);
  if (o.targetVertices > 0 && o.targetVertices < surface.positions.size()) {
    DecimateOptions d;
    d.targetVertices = o.targetVertices;
    d.project = onSurface;
    surface = decimateMesh(surface, d);
    surface.normals.resize(surface.positions.size());
    for (std::size_t v = 0; v < surface.positions.size(); ++v) surface.normals[v] = glm::vec3(glm::normalize(headGradient(glm::dvec3(surface.positions[v]))));
  }

  std::vector<int> chart(surface.triangles.size());
  std::vector<glm::dvec3> centroid(surface.triangles.size());
  for (std::size_t t = 0; t < surface.triangles.size(); ++t) {
    const glm::uvec3& tri = surface.triangles[t];
    centroid[t] = (glm::dvec3(surface.positions[tri.x]) + glm::dvec3(surface.positions[tri.y]) + glm::dvec3(surface.positions[tri.z])) / 3.0;
    chart[t] = static_cast<int>(chartOf(centroid[t]));
  }
  // Rough flattenings with +y up, each seen from outside so that it is not mirrored.
  auto cylinder = [](double turn) {
    return [turn](const glm::dvec3& p) {
      double a = azimuthDeg(p) - turn;
      a -= 360.0 * std::round(a / 360.0);
      return glm::dvec2(0.09 * a * kPi / 180.0, p.y);
    };
  };
  std::vector<AtlasChart> charts(6);
  // The face pinned on its mid-line, forehead and chin, so the map stays symmetric.
  charts[int(HeadChart::Face)] = {1.0, cylinder(0), {glm::dvec3(0, 0.075, 0.09), glm::dvec3(0, -0.10, 0.06)}};
  // The back of the head and the neck, pinned either side of their cut up the back.
  charts[int(HeadChart::Back)] = {kRestDensity, cylinder(180), {glm::dvec3(-0.03, 0.0, -0.105), glm::dvec3(0.03, 0.0, -0.105)}};
  charts[int(HeadChart::Neck)] = {kNeckDensity, cylinder(0), {glm::dvec3(-0.03, -0.14, -0.06), glm::dvec3(0.03, -0.14, -0.06)}};
  charts[int(HeadChart::EarLeft)] = {kEarDensity, [](const glm::dvec3& p) { return glm::dvec2(p.z, p.y); }, {}};
  charts[int(HeadChart::EarRight)] = {kEarDensity, [](const glm::dvec3& p) { return glm::dvec2(-p.z, p.y); }, {}};
  charts[int(HeadChart::Cap)] = {kCapDensity, [](const glm::dvec3& p) { return glm::dvec2(p.x, p.z); }, {}};
  smoothCharts(surface, chart);
  // The neck is a tube: cut it up the back, where its triangles change side;
  // the back of the head opens along its midline from the nape up to the crown.
  auto seam = [&](std::size_t a, std::size_t b) {
    const bool sides = centroid[a].z < kAxisZ && centroid[b].z < kAxisZ && (centroid[a].x < 0) != (centroid[b].x < 0);
    return sides && (chart[a] == int(HeadChart::Neck) || (chart[a] == int(HeadChart::Back) && centroid[a].y < kBackSeamTopY));
  };
  AtlasResult atlas = buildUvAtlas(surface, chart, charts, seam);

  DefaultHead head;
  head.mesh = std::move(atlas.mesh);
  MeshData& m = head.mesh;
  agreeNormalsWithTriangles(m);
  head.triangleChart.reserve(m.triangles.size());
  for (int c : atlas.triangleChart) head.triangleChart.push_back(static_cast<HeadChart>(c));
  if (o.scale != 1.0f)
    for (glm::vec3& p : m.positions) p *= o.scale;
  return head;
}

}  // namespace

DefaultHead makeDefaultHeadWithCharts(const HeadOptions& o) {
  static std::mutex mutex;
  static std::map<std::tuple<double, std::size_t, float>, DefaultHead> built;
  std::lock_guard<std::mutex> lock(mutex);
  const auto key = std::make_tuple(o.cellMm, o.targetVertices, o.scale);
  auto it = built.find(key);
  if (it == built.end()) {
    if (built.size() >= 4) built.clear();  // a few variants at most: each is a few MB
    it = built.emplace(key, buildHead(o)).first;
  }
  return it->second;
}

MeshData makeDefaultHead(const HeadOptions& o) { return makeDefaultHeadWithCharts(o).mesh; }

glm::vec2 defaultHeadUvNear(const glm::dvec3& point) {
  const DefaultHead head = makeDefaultHeadWithCharts();
  std::size_t best = 0;
  double d = INFINITY;
  for (std::size_t v = 0; v < head.mesh.positions.size(); ++v) {
    const double e = glm::distance(glm::dvec3(head.mesh.positions[v]), point);
    if (e < d) d = e, best = v;
  }
  return head.mesh.uvs[best];
}

}  // namespace skg
