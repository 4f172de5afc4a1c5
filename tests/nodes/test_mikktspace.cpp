// MikkTSpace tangents against an independent per-corner computation (double
// precision, dP/du from the inverse of the UV Jacobian, corners grouped by
// vertex and orientation without looking at connectivity), on analytic
// meshes, the default head and LeePerrySmith's mirrored UVs.
#include <gtest/gtest.h>

#include <cmath>

#include "mesh/DefaultHead.h"
#include "mesh/MeshFile.h"
#include "mesh/MikkTSpace.h"
#include "MikkTSpaceReference.h"
#include "support/TestPaths.h"

using namespace skg;

namespace {

test::MikkAgreement compare(const MeshData& m) { return test::compareMikk(m, mikkTSpaceCornerTangents(m)); }

// A grid over [0,1]^2; mirrored = the right half's u runs back (u = 1 - u'),
// sharing the middle column, as a mirrored face layout does.
MeshData planeGrid(int n, bool mirrored) {
  MeshData m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const float x = float(i) / n, y = float(j) / n;
      m.positions.emplace_back(x, y, 0.1f * std::sin(3 * x) * std::cos(2 * y));
      m.normals.emplace_back(0, 0, 1);
      m.uvs.emplace_back(mirrored && x > 0.5f ? 1.0f - x : x, y);
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const unsigned a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      m.triangles.emplace_back(a, b, d);
      m.triangles.emplace_back(a, d, c);
    }
  return m;
}

}  // namespace

TEST(MikkTSpace, FlatGridTangentIsPlusUAndSignPositive) {
  MeshData m = planeGrid(8, false);
  for (auto& p : m.positions) p.z = 0;
  for (const glm::vec4& t : mikkTSpaceCornerTangents(m)) {
    EXPECT_NEAR(t.x, 1.0f, 1e-6f);
    EXPECT_NEAR(t.y, 0.0f, 1e-6f);
    EXPECT_EQ(t.w, 1.0f);
  }
}

TEST(MikkTSpace, MirroredHalfGetsMinusUAndNegativeSignAndTheSeamIsSplit) {
  const MeshData m = planeGrid(8, true);
  const std::vector<glm::vec4> corners = mikkTSpaceCornerTangents(m);
  for (std::size_t f = 0; f < m.triangles.size(); ++f) {
    const glm::uvec3 t = m.triangles[f];
    const float cx = (m.positions[t.x].x + m.positions[t.y].x + m.positions[t.z].x) / 3;
    for (int k = 0; k < 3; ++k) {
      const glm::vec4& c = corners[f * 3 + k];
      if (cx > 0.5f) {
        EXPECT_EQ(c.w, -1.0f);
        EXPECT_LT(c.x, -0.9f);  // dP/du points to -x on the mirrored half
      } else {
        EXPECT_EQ(c.w, 1.0f);
        EXPECT_GT(c.x, 0.9f);
      }
    }
  }
  const TangentMesh welded = weldCornerTangents(m, corners);
  EXPECT_EQ(welded.mesh.positions.size(), m.positions.size() + 9);  // the 9 vertices of the middle column, twice
  for (std::size_t f = 0; f < m.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(welded.tangents[welded.mesh.triangles[f][k]], corners[f * 3 + k]);
}

TEST(MikkTSpace, AgreesWithIndependentComputationOnMirroredGrid) {
  const test::MikkAgreement a = compare(planeGrid(24, true));
  EXPECT_LE(a.meanAngleDeg, 0.01);
  EXPECT_EQ(a.signAgreement, 1.0);
  EXPECT_GT(a.mirrored, 0u);
}

TEST(MikkTSpace, ZeroUvAreaTrianglesTakeTheirVertexTangent) {
  MeshData m = planeGrid(4, false);
  // Collapse one triangle's UVs onto a line: it adds nothing, its corners
  // still get the (+u) tangent of their vertices' other triangles.
  const unsigned extra = static_cast<unsigned>(m.positions.size());
  const glm::uvec3 t0 = m.triangles[0];
  for (int k = 0; k < 3; ++k) {
    m.positions.push_back(m.positions[t0[k]]);
    m.normals.push_back(m.normals[t0[k]]);
    m.uvs.emplace_back(0.3f, 0.3f);
  }
  m.triangles.emplace_back(extra, extra + 1, extra + 2);
  const std::vector<glm::vec4> c = mikkTSpaceCornerTangents(m);
  for (int k = 0; k < 3; ++k) {
    const glm::vec4 t = c[(m.triangles.size() - 1) * 3 + k];
    EXPECT_NEAR(glm::length(glm::vec3(t)), 1.0f, 1e-5f);
    EXPECT_NEAR(glm::dot(glm::vec3(t), glm::normalize(m.normals[extra + k])), 0.0f, 1e-5f);
  }
}

TEST(MikkTSpace, AgreesWithIndependentComputationOnTheDefaultHead) {
  const test::MikkAgreement a = compare(makeDefaultHead());
  EXPECT_LE(a.meanAngleDeg, 0.5);
  EXPECT_EQ(a.signAgreement, 1.0);
  RecordProperty("mean_angle_deg", std::to_string(a.meanAngleDeg));
}

TEST(MikkTSpace, AgreesWithIndependentComputationOnLeePerrySmithMirroredVertices) {
  SKG_REQUIRE_SHARED_DATA("heads/LeePerrySmith/LeePerrySmith.glb");
  MeshLoadOptions o;
  o.flipV = true;  // its textures' UV origin (docs/heads.md)
  const MeshData lee = loadMeshFile(test::sharedData() / "heads/LeePerrySmith/LeePerrySmith.glb", o);
  const test::MikkAgreement a = compare(lee);
  std::cout << "LeePerrySmith: " << a.corners << " corners, " << a.mirrored << " mirrored; mean " << a.meanAngleDeg
            << " deg, max " << a.maxAngleDeg << " deg, sign " << 100 * a.signAgreement << " %\n";
  EXPECT_LE(a.meanAngleDeg, 0.5);
  EXPECT_EQ(a.signAgreement, 1.0);
  EXPECT_GT(a.mirrored, 0u) << "LeePerrySmith's layout has mirrored triangles";
}
