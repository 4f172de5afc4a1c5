// Meshing an implicit surface, conformal flattening, the atlas and the UV
// rasteriser on cases with a known answer.
#include <algorithm>
#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "mesh/ConformalMap.h"
#include "mesh/Decimate.h"
#include "mesh/SurfaceNets.h"
#include "mesh/UvAtlas.h"
#include "mesh/UvDistortion.h"
#include "mesh/UvRaster.h"

using namespace skg;

namespace {

constexpr double kPi = 3.14159265358979323846;

MeshData sphere(double radius, double cell) {
  SurfaceNetOptions o;
  o.lo = glm::dvec3(-radius - 3 * cell);
  o.hi = glm::dvec3(radius + 3 * cell);
  o.cell = cell;
  return meshImplicitSurface([radius](const glm::dvec3& p) { return glm::length(p) - radius; }, o);
}

// Every edge used once in each direction (closed, consistently wound) and the
// Euler characteristic of a sphere.
void expectClosedGenusZero(const MeshData& m) {
  std::map<std::pair<unsigned, unsigned>, int> directed;
  for (const glm::uvec3& t : m.triangles)
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  int bad = 0;
  for (const auto& [e, n] : directed) bad += n != 1 || directed.count({e.second, e.first}) != 1;
  EXPECT_EQ(bad, 0) << "edges not used exactly once each way";
  EXPECT_EQ(long(m.positions.size()) - long(directed.size() / 2) + long(m.triangles.size()), 2);
}

// A grid patch of (n + 1)^2 vertices over [0, 1]^2 lifted by `lift`, wound counter-clockwise seen from +z.
void gridPatch(int n, const std::function<glm::dvec3(double, double)>& lift, std::vector<glm::dvec3>& p, std::vector<glm::uvec3>& t) {
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) p.push_back(lift(double(i) / n, double(j) / n));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const unsigned a = j * (n + 1) + i, b = a + n + 1;
      t.emplace_back(a, a + 1, b + 1);
      t.emplace_back(a, b + 1, b);
    }
}

// Anisotropy and area ratio (UV over surface) of each triangle of a flattening.
void distortion(const std::vector<glm::dvec3>& p, const std::vector<glm::uvec3>& t, const std::vector<glm::dvec2>& uv, double& worstAnisotropy,
                double& areaSpread, int& mirrored) {
  worstAnisotropy = 1.0, mirrored = 0;
  double lo = INFINITY, hi = 0;
  for (const glm::uvec3& tri : t) {
    MeshData m;
    m.positions = {glm::vec3(p[tri.x]), glm::vec3(p[tri.y]), glm::vec3(p[tri.z])};
    m.normals.assign(3, glm::vec3(0, 0, 1));
    m.uvs = {glm::vec2(uv[tri.x]), glm::vec2(uv[tri.y]), glm::vec2(uv[tri.z])};
    m.triangles = {{0, 1, 2}};
    const TriangleDistortion d = uvDistortion(m, cv::Size(1, 1))[0];
    worstAnisotropy = std::max(worstAnisotropy, d.anisotropy);
    lo = std::min(lo, d.texelsPerCm2), hi = std::max(hi, d.texelsPerCm2);
    const glm::dvec2 e = uv[tri.y] - uv[tri.x], f = uv[tri.z] - uv[tri.x];
    mirrored += e.x * f.y - e.y * f.x <= 0;
  }
  areaSpread = hi / lo;
}

}  // namespace

TEST(SurfaceNets, ASphereMeshesClosedOutwardAndOnItsSurface) {
  const MeshData m = sphere(0.5, 0.05);
  ASSERT_GT(m.positions.size(), 300u);
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    ASSERT_NEAR(glm::length(m.positions[v]), 0.5f, 1e-4f) << "projected onto the zero level";
    ASSERT_GT(glm::dot(m.normals[v], glm::normalize(m.positions[v])), 0.9999f) << "the gradient's normal";
  }
  expectClosedGenusZero(m);
  double volume = 0;
  for (const glm::uvec3& t : m.triangles) volume += glm::dot(glm::dvec3(m.positions[t.x]), glm::cross(glm::dvec3(m.positions[t.y]), glm::dvec3(m.positions[t.z]))) / 6;
  EXPECT_NEAR(volume, 4.0 / 3.0 * kPi * 0.125, 0.01) << "outward: positive volume, the sphere's";
}

TEST(SurfaceNets, RefusesAnEmptyBoxOrAnAbsurdGrid) {
  SurfaceNetOptions o;
  o.cell = 0;
  EXPECT_THROW(meshImplicitSurface([](const glm::dvec3&) { return 1.0; }, o), std::invalid_argument);
  o.cell = 1e-6;
  EXPECT_THROW(meshImplicitSurface([](const glm::dvec3&) { return 1.0; }, o), std::invalid_argument);
}

TEST(ConformalMap, APlaneFlattensToASimilarCopyAndACylinderIsometrically) {
  std::vector<glm::dvec3> p;
  std::vector<glm::uvec3> t;
  gridPatch(30, [](double u, double v) { return glm::dvec3(0.3 * u + 0.1 * v, 0.2 * v, 0.05 * u); }, p, t);
  ConformalMapResult r = conformalMap(p, t);
  double aniso, spread;
  int mirrored;
  distortion(p, t, r.uv, aniso, spread, mirrored);
  EXPECT_LT(aniso, 1.0001) << "a plane is flattened without any distortion";
  EXPECT_LT(spread, 1.0002);
  EXPECT_EQ(mirrored, 0);
  // Half a cylinder is developable: a conformal map of it is an isometry up to scale.
  p.clear(), t.clear();
  gridPatch(40, [](double u, double v) { return glm::dvec3(std::sin(kPi * (u - 0.5)), v, std::cos(kPi * (u - 0.5))); }, p, t);
  r = conformalMap(p, t);
  distortion(p, t, r.uv, aniso, spread, mirrored);
  EXPECT_LT(aniso, 1.03);
  EXPECT_LT(spread, 1.05);
  EXPECT_EQ(mirrored, 0);
}

TEST(ConformalMap, AHemisphereKeepsItsAnglesWhereaProjectionCannot) {
  // A cap of a sphere up to 60 degrees from the pole, more than 2,000 vertices (the multilevel start).
  std::vector<glm::dvec3> p;
  std::vector<glm::uvec3> t;
  gridPatch(60, [](double u, double v) {
    const double a = 2 * u - 1, b = 2 * v - 1, r = std::max(std::abs(a), std::abs(b)), polar = r * kPi / 3;
    const double azimuth = r > 0 ? std::atan2(b, a) : 0.0;
    return glm::dvec3(std::sin(polar) * std::cos(azimuth), std::sin(polar) * std::sin(azimuth), std::cos(polar));
  }, p, t);
  const ConformalMapResult r = conformalMap(p, t);
  double aniso, spread;
  int mirrored;
  distortion(p, t, r.uv, aniso, spread, mirrored);
  std::vector<glm::dvec2> projection;
  for (const auto& q : p) projection.emplace_back(q.x, q.y);
  double projAniso, projSpread;
  int projMirrored;
  distortion(p, t, projection, projAniso, projSpread, projMirrored);
  std::printf("cap: conformal anisotropy %.3f (projection %.3f), area spread %.2f, %d iterations\n", aniso, projAniso, spread, r.iterations);
  EXPECT_LT(aniso, 1.25) << "worst triangle of the grid's corners";
  EXPECT_GT(projAniso, 1.9);
  EXPECT_EQ(mirrored, 0);
  EXPECT_LT(r.residual, 1e-3);
}

TEST(ConformalMap, RefusesADegeneratePatchOrBadPins) {
  std::vector<glm::dvec3> p{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  EXPECT_THROW(conformalMap(p, {{0, 1, 2}}), std::invalid_argument);
  p[2] = {0, 1, 0};
  ConformalMapOptions o;
  o.pinA = 0, o.pinB = 0;
  EXPECT_THROW(conformalMap(p, {{0, 1, 2}}, {}, o), std::invalid_argument);
  EXPECT_THROW(conformalMap(p, {{0, 1, 2}}, {{0, 0}}), std::invalid_argument);
}

TEST(UvAtlas, ASphereCutIntoHemispheresPacksTwoIslandsSplitOnlyAtTheEquator) {
  const MeshData s = sphere(0.5, 0.05);
  std::vector<int> chart(s.triangles.size());
  for (std::size_t t = 0; t < s.triangles.size(); ++t) {
    const glm::uvec3& tri = s.triangles[t];
    chart[t] = (s.positions[tri.x].y + s.positions[tri.y].y + s.positions[tri.z].y) < 0 ? 1 : 0;
  }
  std::vector<AtlasChart> charts(2);
  charts[0] = {1.0, [](const glm::dvec3& p) { return glm::dvec2(p.x, -p.z); }, {}};
  charts[1] = {0.5, [](const glm::dvec3& p) { return glm::dvec2(p.x, p.z); }, {}};
  AtlasOptions o;
  o.map = cv::Size(1024, 512);
  const AtlasResult a = buildUvAtlas(s, chart, charts, {}, o);
  EXPECT_EQ(a.islands, 2);
  // Split vertices: exactly those shared by both hemispheres, each once more.
  std::vector<int> sides(s.positions.size(), 0);
  for (std::size_t t = 0; t < s.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) sides[s.triangles[t][k]] |= 1 << chart[t];
  const auto shared = std::count(sides.begin(), sides.end(), 3);
  EXPECT_EQ(a.mesh.positions.size(), s.positions.size() + std::size_t(shared));
  for (std::size_t v = 0; v < a.mesh.positions.size(); ++v) EXPECT_EQ(a.mesh.positions[v], s.positions[a.sourceVertex[v]]);
  const std::vector<TriangleDistortion> d = uvDistortion(a.mesh, o.map);
  const DistortionSummary upper = summarizeDistortion(d, [&](std::size_t t) { return chart[t] == 0; });
  const DistortionSummary lower = summarizeDistortion(d, [&](std::size_t t) { return chart[t] == 1; });
  EXPECT_LT(upper.anisotropyP95, 1.1);
  EXPECT_NEAR(lower.densityP50 / upper.densityP50, 0.5, 0.08) << "the second chart at half the density";
  for (const auto& uv : a.mesh.uvs) ASSERT_TRUE(uv.x > 0 && uv.x < 1 && uv.y > 0 && uv.y < 1);
  std::vector<int> c(2, 0);
  for (std::size_t t = 0; t < a.mesh.triangles.size(); ++t) c[a.triangleIsland[t]]++;
  EXPECT_GT(c[0], 100);
  EXPECT_GT(c[1], 100);
}

TEST(UvRaster, EachTexelHoldsTheSurfacePointItShows) {
  MeshData m;  // a unit quad with position = (u, v, 0)
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  m.normals.assign(4, glm::vec3(0, 0, 1));
  m.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  const cv::Mat r = rasterizeSurfacePositions(m, cv::Size(40, 20));
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 40; ++x) {
      const cv::Vec4f p = r.at<cv::Vec4f>(y, x);
      ASSERT_EQ(p[3], 1.0f);
      ASSERT_NEAR(p[0], (x + 0.5) / 40, 1e-5);
      ASSERT_NEAR(p[1], 1 - (y + 0.5) / 20, 1e-5) << "row 0 at v = 1";
    }
  m.uvs = {{0, 0}, {0.5f, 0}, {0.5f, 0.5f}, {0, 0.5f}};
  const cv::Mat half = rasterizeSurfacePositions(m, cv::Size(40, 20));
  EXPECT_EQ(half.at<cv::Vec4f>(2, 30)[3], 0.0f) << "outside the layout";
  EXPECT_EQ(half.at<cv::Vec4f>(15, 5)[3], 1.0f);
}

TEST(Decimate, ASphereSimplifiesToItsTargetClosedAndOnItsSurface) {
  const MeshData s = sphere(0.5, 0.02);
  ASSERT_GT(s.positions.size(), 5000u);
  DecimateOptions o;
  o.targetVertices = 800;
  o.project = [](const glm::dvec3& p) { return 0.5 * glm::normalize(p); };
  const MeshData d = decimateMesh(s, o);
  EXPECT_LE(d.positions.size(), 800u);
  EXPECT_GT(d.positions.size(), 700u);
  for (const auto& p : d.positions) ASSERT_NEAR(glm::length(p), 0.5f, 1e-5f) << "collapsed vertices pulled back onto the surface";
  expectClosedGenusZero(d);
  double volume = 0, worst = 1;
  for (const glm::uvec3& t : d.triangles) {
    const glm::dvec3 a(d.positions[t.x]), b(d.positions[t.y]), c(d.positions[t.z]);
    volume += glm::dot(a, glm::cross(b, c)) / 6;
    const double area = 0.5 * glm::length(glm::cross(b - a, c - a)), edges = glm::dot(b - a, b - a) + glm::dot(c - b, c - b) + glm::dot(a - c, a - c);
    worst = std::min(worst, 4.0 * std::sqrt(3.0) * area / edges);
  }
  EXPECT_NEAR(volume, 4.0 / 3.0 * kPi * 0.125, 0.01) << "outward, and the sphere's volume";
  EXPECT_GE(worst, 0.2) << "no slivers";
}
