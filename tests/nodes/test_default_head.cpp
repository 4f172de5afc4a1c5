// DefaultHead: a sculpted head that is a sound closed mesh, a UV atlas that
// keeps texels square with the seams where a modeller puts them, and a
// skin-tone albedo painted from the surface.
#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

#include <gtest/gtest.h>

#include "mesh/DefaultHead.h"
#include "mesh/HeadShape.h"
#include "mesh/MeshTopology.h"
#include "mesh/TangentBake.h"
#include "mesh/UvDistortion.h"

using namespace skg;

namespace {

constexpr double kPi = 3.14159265358979323846;

double azimuthDeg(const glm::vec3& p) { return std::atan2(double(p.x), double(p.z) + 0.012) * 180.0 / kPi; }

// Segment p-q against triangle abc (Moller-Trumbore), strictly inside both.
bool segmentCrossesTriangle(const glm::dvec3& p, const glm::dvec3& q, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  const glm::dvec3 d = q - p, e1 = b - a, e2 = c - a, h = glm::cross(d, e2);
  const double det = glm::dot(e1, h);
  if (std::abs(det) < 1e-18) return false;
  const glm::dvec3 s = p - a;
  const double u = glm::dot(s, h) / det;
  if (u <= 1e-9 || u >= 1 - 1e-9) return false;
  const glm::dvec3 qv = glm::cross(s, e1);
  const double v = glm::dot(d, qv) / det;
  if (v <= 1e-9 || u + v >= 1 - 1e-9) return false;
  const double t = glm::dot(e2, qv) / det;
  return t > 1e-9 && t < 1 - 1e-9;
}

}  // namespace

TEST(DefaultHead, IsAClosedManifoldOfGenusZeroWoundOutward) {
  const MeshData m = makeDefaultHead();
  EXPECT_GE(m.positions.size(), 15000u);
  EXPECT_LE(m.positions.size(), 60000u);
  const std::vector<unsigned> w = weldedVertexIds(m.positions);
  // Every edge is used twice, once in each direction: closed, manifold, consistently wound.
  std::map<std::pair<unsigned, unsigned>, int> directed;
  for (const glm::uvec3& t : m.triangles)
    for (int k = 0; k < 3; ++k) ++directed[{w[t[k]], w[t[(k + 1) % 3]]}];
  int unpaired = 0, repeated = 0;
  for (const auto& [e, n] : directed) {
    repeated += n != 1;
    const auto back = directed.find({e.second, e.first});
    unpaired += back == directed.end() || back->second != 1;
  }
  EXPECT_EQ(unpaired, 0) << "edges without exactly one opposite twin (holes, non-manifold edges or flipped triangles)";
  EXPECT_EQ(repeated, 0);
  // Non-manifold vertices: the triangles around each vertex form one fan.
  std::vector<std::vector<std::pair<unsigned, unsigned>>> fan(*std::max_element(w.begin(), w.end()) + 1);
  for (const glm::uvec3& t : m.triangles)
    for (int k = 0; k < 3; ++k) fan[w[t[k]]].emplace_back(w[t[(k + 1) % 3]], w[t[(k + 2) % 3]]);
  int pinched = 0;
  for (const auto& f : fan) {
    if (f.empty()) continue;
    std::unordered_map<unsigned, unsigned> next;
    for (const auto& [a, b] : f) next[a] = b;
    std::size_t walked = 1;
    for (unsigned at = next[f[0].first]; at != f[0].first && walked <= f.size(); at = next[at]) ++walked;
    pinched += walked != f.size();
  }
  EXPECT_EQ(pinched, 0);
  const long vertices = static_cast<long>(fan.size()), edges = static_cast<long>(directed.size() / 2), faces = static_cast<long>(m.triangles.size());
  EXPECT_EQ(vertices - edges + faces, 2) << "Euler characteristic of a sphere: no handles, one piece";
  double volume = 0;
  for (const glm::uvec3& t : m.triangles) volume += glm::dot(glm::dvec3(m.positions[t.x]), glm::cross(glm::dvec3(m.positions[t.y]), glm::dvec3(m.positions[t.z]))) / 6;
  EXPECT_NEAR(volume * 1e6, 5000, 400) << "cm^3: head, neck and the top of the shoulders, wound outward";
  // Smooth, outward shading: unit normals agreeing with every triangle's face normal.
  for (const auto& n : m.normals) ASSERT_NEAR(glm::length(n), 1.0f, 1e-4f);
  int disagree = 0;
  for (const auto& t : m.triangles) {
    const glm::vec3 fn = glm::cross(m.positions[t.y] - m.positions[t.x], m.positions[t.z] - m.positions[t.x]);
    for (int k = 0; k < 3; ++k) disagree += glm::dot(fn, m.normals[t[k]]) <= 0;
  }
  EXPECT_EQ(disagree, 0);
}

TEST(DefaultHead, TheSkinDoesNotIntersectItself) {
  const MeshData m = makeDefaultHead();
  const std::vector<unsigned> w = weldedVertexIds(m.positions);
  // Triangles binned in a 6 mm grid; every edge tested against the triangles of
  // the cells it touches that share no vertex with it.
  const double cell = 0.006;
  auto key = [&](const glm::dvec3& p) {
    const glm::ivec3 c(glm::floor(p / cell));
    return (std::int64_t(c.x + 512) << 20) | (std::int64_t(c.y + 512) << 10) | std::int64_t(c.z + 512);
  };
  std::unordered_map<std::int64_t, std::vector<unsigned>> bins;
  for (unsigned t = 0; t < m.triangles.size(); ++t) {
    glm::dvec3 lo(1e9), hi(-1e9);
    for (int k = 0; k < 3; ++k) lo = glm::min(lo, glm::dvec3(m.positions[m.triangles[t][k]])), hi = glm::max(hi, glm::dvec3(m.positions[m.triangles[t][k]]));
    for (double x = std::floor(lo.x / cell) * cell; x <= hi.x; x += cell)
      for (double y = std::floor(lo.y / cell) * cell; y <= hi.y; y += cell)
        for (double z = std::floor(lo.z / cell) * cell; z <= hi.z; z += cell) bins[key(glm::dvec3(x, y, z) + 0.5 * cell)].push_back(t);
  }
  int crossings = 0;
  for (unsigned t = 0; t < m.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const unsigned a = m.triangles[t][k], b = m.triangles[t][(k + 1) % 3];
      const glm::dvec3 p(m.positions[a]), q(m.positions[b]);
      for (unsigned o : bins[key(0.5 * (p + q))]) {
        const glm::uvec3& u = m.triangles[o];
        if (w[u.x] == w[a] || w[u.y] == w[a] || w[u.z] == w[a] || w[u.x] == w[b] || w[u.y] == w[b] || w[u.z] == w[b]) continue;
        crossings += segmentCrossesTriangle(p, q, glm::dvec3(m.positions[u.x]), glm::dvec3(m.positions[u.y]), glm::dvec3(m.positions[u.z]));
      }
    }
  EXPECT_EQ(crossings, 0);
}

TEST(DefaultHead, ProportionsAndFeaturesOfAnAdultHead) {
  const MeshData m = makeDefaultHead();
  const MeshBounds b = meshBounds(m.positions);
  // Head with ears ~17 cm wide and ~22 cm deep; crown to chin ~21 cm; the neck down to the shoulders.
  double headWidth = 0, shoulders = 0, chin = 0;
  for (const auto& p : m.positions) {
    if (p.y > -0.06) headWidth = std::max(headWidth, 2.0 * std::abs(p.x));
    if (p.y < -0.19) shoulders = std::max(shoulders, 2.0 * std::abs(p.x));
    if (std::abs(p.x) < 0.01 && p.z > 0.065 && p.y > -0.15) chin = std::min(chin, double(p.y));
  }
  EXPECT_NEAR(headWidth, 0.17, 0.02);
  EXPECT_NEAR(b.max.y - chin, 0.215, 0.02) << "crown to chin";
  EXPECT_GT(shoulders, headWidth) << "the shoulders' top is wider than the head";
  EXPECT_NEAR(b.max.z - b.min.z, 0.235, 0.03);
  // The nose tip is the front-most point, on the mid-line, below the eyes.
  const auto front = std::max_element(m.positions.begin(), m.positions.end(), [](auto& a, auto& c) { return a.z < c.z; });
  EXPECT_NEAR(front->x, 0.0f, 0.004f);
  EXPECT_LT(front->y, 0.0f);
  EXPECT_GT(front->y, -0.04f);
  // Features in the field: the eye sockets sink behind the brow; the nostrils
  // open either side of the columella; the mouth line parts the lips; the
  // concha is a bowl inside the ear's rim.
  auto inside = [](double x, double y, double z) { return headDistance(glm::dvec3(x, y, z)) < 0; };
  const glm::dvec3 brow = headLandmark("forehead", 1);
  EXPECT_TRUE(inside(0.032, 0.0105, 0.082)) << "a closed eyelid over the eyeball";
  EXPECT_FALSE(inside(0.032, 0.0105, 0.09)) << "the eye sits behind the brow ridge's front";
  EXPECT_GT(brow.z, 0.07);
  EXPECT_FALSE(inside(0.0064, -0.0345, 0.1075)) << "a nostril";
  EXPECT_TRUE(inside(0.0, -0.032, 0.1075)) << "the columella between them";
  EXPECT_FALSE(inside(0.0, -0.0522, 0.1045)) << "the mouth line";
  EXPECT_TRUE(inside(0.0, -0.0455, 0.1035)) << "the upper lip";
  EXPECT_TRUE(inside(0.0, -0.0585, 0.1005)) << "the lower lip";
  int earVertices = 0;
  for (const auto& p : m.positions) earVertices += std::abs(p.x) > 0.082 && p.y > -0.04 && p.y < 0.035;
  EXPECT_GT(earVertices, 150) << "ears standing off both sides of the head";
}

TEST(DefaultHead, UvAtlasKeepsTexelsSquareAndTheRestAtOverAThirdOfTheFacesDensity) {
  const DefaultHead head = makeDefaultHeadWithCharts();
  const MeshData& m = head.mesh;
  for (const auto& uv : m.uvs) ASSERT_TRUE(uv.x >= 0 && uv.x <= 1 && uv.y >= 0 && uv.y <= 1);
  const std::vector<TriangleDistortion> d = uvDistortion(m, cv::Size(4096, 2048));
  auto chartIs = [&](HeadChart c) { return [&, c](std::size_t t) { return head.triangleChart[t] == c; }; };
  const DistortionSummary face = summarizeDistortion(d, chartIs(HeadChart::Face));
  const DistortionSummary skin = summarizeDistortion(d, [&](std::size_t t) { return head.triangleChart[t] != HeadChart::Cap; });
  const char* names[] = {"face", "back", "neck", "ear (left)", "ear (right)", "cap (not skin)"};
  for (int c = 0; c < 6; ++c) {
    const DistortionSummary s = summarizeDistortion(d, chartIs(HeadChart(c)));
    std::printf("%-15s %6.0f cm^2  anisotropy p50 %.2f p95 %.2f  texels/cm^2 p10 %5.0f p50 %5.0f p90 %5.0f\n", names[c], s.surfaceCm2, s.anisotropyP50,
                s.anisotropyP95, s.densityP10, s.densityP50, s.densityP90);
    if (c != int(HeadChart::Face) && c != int(HeadChart::Cap)) {
      EXPECT_GE(s.densityP50, face.densityP50 / 3.0) << names[c] << ": the rest keeps at least a third of the face's texel density";
    }
  }
  std::printf("%-15s %6.0f cm^2  anisotropy p50 %.2f p95 %.2f  texels/cm^2 p10 %5.0f p50 %5.0f p90 %5.0f\n", "whole skin", skin.surfaceCm2, skin.anisotropyP50,
              skin.anisotropyP95, skin.densityP10, skin.densityP50, skin.densityP90);
  EXPECT_LE(face.anisotropyP95, 1.5);
  EXPECT_LE(skin.anisotropyP95, 2.5);
  EXPECT_GT(face.densityP50, 2800) << "texels/cm^2 of a 4096 x 2048 map on the face";
  // Islands do not overlap: texel centres covered by two triangles of different islands.
  const int W = 1024, H = 512;
  std::vector<int> owner(W * H, -1);
  int overlaps = 0;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    glm::dvec2 q[3];
    for (int k = 0; k < 3; ++k) q[k] = glm::dvec2(m.uvs[m.triangles[t][k]].x * W - 0.5, (1 - m.uvs[m.triangles[t][k]].y) * H - 0.5);
    const double det = (q[1].x - q[0].x) * (q[2].y - q[0].y) - (q[2].x - q[0].x) * (q[1].y - q[0].y);
    if (std::abs(det) < 1e-12) continue;
    for (int y = std::max(0, int(std::ceil(std::min({q[0].y, q[1].y, q[2].y})))); y <= std::min(H - 1, int(std::max({q[0].y, q[1].y, q[2].y}))); ++y)
      for (int x = std::max(0, int(std::ceil(std::min({q[0].x, q[1].x, q[2].x})))); x <= std::min(W - 1, int(std::max({q[0].x, q[1].x, q[2].x}))); ++x) {
        const double s = ((x - q[0].x) * (q[2].y - q[0].y) - (q[2].x - q[0].x) * (y - q[0].y)) / det;
        const double r = ((q[1].x - q[0].x) * (y - q[0].y) - (x - q[0].x) * (q[1].y - q[0].y)) / det;
        if (s < 1e-6 || r < 1e-6 || s + r > 1 - 1e-6) continue;
        int& o = owner[y * W + x];
        overlaps += o >= 0 && head.triangleChart[o] != head.triangleChart[t];
        o = static_cast<int>(t);
      }
  }
  EXPECT_EQ(overlaps, 0);
}

TEST(DefaultHead, OneFaceIslandFromForeheadToChinAndEarToEarWithItsSeamsOutOfSight) {
  const DefaultHead head = makeDefaultHeadWithCharts();
  const MeshData& m = head.mesh;
  // Vertices of the face chart, and which of them lie on its border (an edge with one face triangle).
  std::map<std::pair<unsigned, unsigned>, int> edgeUse;
  std::vector<char> inFace(m.positions.size(), 0);
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    if (head.triangleChart[t] != HeadChart::Face) continue;
    const glm::uvec3& tri = m.triangles[t];
    for (int k = 0; k < 3; ++k) {
      inFace[tri[k]] = 1;
      ++edgeUse[{std::min(tri[k], tri[(k + 1) % 3]), std::max(tri[k], tri[(k + 1) % 3])}];
    }
  }
  // The landmarks of the face lie on it.
  for (const char* name : {"forehead", "nose", "cheek", "chin"})
    for (double side : {-1.0, 1.0}) {
      const glm::dvec3 p = headLandmark(name, side);
      std::size_t best = 0;
      for (std::size_t v = 0; v < m.positions.size(); ++v)
        if (glm::distance(glm::dvec3(m.positions[v]), p) < glm::distance(glm::dvec3(m.positions[best]), p)) best = v;
      EXPECT_TRUE(inFace[best]) << name << " " << side;
    }
  // Its border runs behind the ears, through the hair above the forehead and under the chin:
  // none of it in front of the ears between the brow's hairline and the jaw.
  int inSight = 0, border = 0;
  double widest = 0;
  for (const auto& [e, n] : edgeUse) {
    if (n != 1) continue;
    ++border;
    const glm::vec3 p = 0.5f * (m.positions[e.first] + m.positions[e.second]);
    widest = std::max(widest, std::abs(azimuthDeg(p)));
    inSight += std::abs(azimuthDeg(p)) < 75 && p.y > -0.075 && p.y < 0.07;
  }
  EXPECT_GT(border, 100);
  EXPECT_EQ(inSight, 0);
  EXPECT_GT(widest, 90) << "ear to ear";
  // One island: the face chart's triangles connect through its edges.
  std::vector<std::size_t> faceTriangles;
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    if (head.triangleChart[t] == HeadChart::Face) faceTriangles.push_back(t);
  std::map<std::pair<unsigned, unsigned>, std::vector<std::size_t>> byEdge;
  for (std::size_t t : faceTriangles)
    for (int k = 0; k < 3; ++k) {
      const unsigned a = m.triangles[t][k], b = m.triangles[t][(k + 1) % 3];
      byEdge[{std::min(a, b), std::max(a, b)}].push_back(t);
    }
  std::map<std::size_t, std::vector<std::size_t>> adjacent;
  for (const auto& [e, ts] : byEdge)
    if (ts.size() == 2) adjacent[ts[0]].push_back(ts[1]), adjacent[ts[1]].push_back(ts[0]);
  std::map<std::size_t, char> seen{{faceTriangles[0], 1}};
  std::vector<std::size_t> stack{faceTriangles[0]};
  while (!stack.empty()) {
    const std::size_t t = stack.back();
    stack.pop_back();
    for (std::size_t o : adjacent[t])
      if (seen.emplace(o, 1).second) stack.push_back(o);
  }
  EXPECT_EQ(seen.size(), faceTriangles.size());
}

TEST(DefaultHead, FramesBakeCleanlyAcrossTheIslandSeams) {
  const MeshData m = makeDefaultHead();
  for (const TangentFramesData& f : {bakePaperFrames(m), bakeStandardFrames(m)})
    for (std::size_t i = 0; i < f.dU.size(); ++i) {
      ASSERT_NEAR(glm::length(f.dU[i]), 1.0f, 1e-3f) << f.basis << " " << i;
      ASSERT_EQ(f.handedness[i], 1.0f) << f.basis << ": the layout mirrors nothing";
    }
}

TEST(DefaultHead, ScaleOnlyScalesTheMesh) {
  HeadOptions twice;
  twice.scale = 2.0f;
  const MeshData a = makeDefaultHead(), b = makeDefaultHead(twice);
  ASSERT_EQ(a.positions.size(), b.positions.size());
  for (std::size_t v = 0; v < a.positions.size(); v += 97) {
    EXPECT_NEAR(b.positions[v].x, 2.0f * a.positions[v].x, 1e-6f);
    EXPECT_EQ(a.uvs[v], b.uvs[v]);
  }
}

TEST(DefaultHead, AlbedoIsSkinWithRedderCheeksAndAlphaOnTheIslands) {
  const cv::Mat a = makeHeadAlbedo(1024, 512, 1);
  ASSERT_EQ(a.type(), CV_32FC4);
  auto at = [&](const char* landmark) {
    const glm::vec2 uv = defaultHeadUvNear(headLandmark(landmark, 1));
    return a.at<cv::Vec4f>(static_cast<int>((1 - uv.y) * 512), static_cast<int>(uv.x * 1024));
  };
  const cv::Vec4f cheek = at("cheek"), forehead = at("forehead"), corner = a.at<cv::Vec4f>(511, 1023);
  EXPECT_GT(cheek[0] / cheek[1], forehead[0] / forehead[1]) << "cheeks redder than the forehead";
  EXPECT_GT(forehead[0] + forehead[1] + forehead[2], cheek[0] + cheek[1] + cheek[2]) << "forehead lighter";
  EXPECT_GT(cheek[0], cheek[1]);
  EXPECT_GT(cheek[1], cheek[2]) << "skin: R > G > B";
  EXPECT_EQ(cheek[3], 1.0f);
  EXPECT_EQ(corner[3], 0.0f) << "a corner outside the islands";
  EXPECT_GT(corner[0], corner[2]) << "outside the islands: still skin tone (mipmaps)";
  // Alpha covers what the islands cover.
  const std::vector<TriangleDistortion> d = uvDistortion(makeDefaultHead(), cv::Size(1024, 512));
  double uvArea = 0;
  for (const auto& t : d) uvArea += t.uvArea;
  EXPECT_NEAR(cv::mean(a)[3], uvArea, 0.01);
}
