// LoadMesh, TangentBake and SaveMesh on analytic meshes with known
// parameterisations, on the real heads in ../shared/data, and on bad files.
#include <fstream>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstring>

#include "export/GltfWriter.h"
#include "mesh/MeshFile.h"
#include "mesh/MikkTSpace.h"
#include "mesh/TangentBake.h"
#include "support/TestPaths.h"

using namespace skg;

namespace {

constexpr float kPi = 3.14159265358979f;

double angleDeg(glm::vec3 a, glm::vec3 b) {
  const glm::dvec3 u(glm::normalize(a)), v(glm::normalize(b));
  return std::atan2(glm::length(glm::cross(u, v)), glm::dot(u, v)) * 180.0 / kPi;
}

// A (cols+1) x (rows+1) vertex grid over [0,1]^2 in (u, v), mapped by P, with
// analytic derivatives; the seam column u = 1 duplicates u = 0.
struct Analytic {
  MeshData mesh;
  std::vector<glm::vec3> dPdu, dPdv;
};

template <class F, class DU, class DV>
Analytic grid(int cols, int rows, F P, DU du, DV dv) {
  Analytic a;
  for (int j = 0; j <= rows; ++j)
    for (int i = 0; i <= cols; ++i) {
      const float u = float(i) / cols, v = float(j) / rows;
      a.mesh.positions.push_back(P(u, v));
      a.mesh.uvs.emplace_back(u, v);
      a.dPdu.push_back(du(u, v));
      a.dPdv.push_back(dv(u, v));
      a.mesh.normals.push_back(glm::normalize(glm::cross(du(u, v), dv(u, v))));
    }
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) {
      const unsigned a0 = j * (cols + 1) + i, a1 = a0 + 1, b0 = a0 + cols + 1, b1 = b0 + 1;
      a.mesh.triangles.emplace_back(a0, a1, b1);
      a.mesh.triangles.emplace_back(a0, b1, b0);
    }
  return a;
}

Analytic plane() {
  return grid(10, 10, [](float u, float v) { return glm::vec3(2 * u, 3 * v, 0); }, [](float, float) { return glm::vec3(2, 0, 0); },
              [](float, float) { return glm::vec3(0, 3, 0); });
}

Analytic cylinder() {
  return grid(
      64, 8, [](float u, float v) { return glm::vec3(std::cos(2 * kPi * u), std::sin(2 * kPi * u), 2 * v); },
      [](float u, float) { return glm::vec3(-std::sin(2 * kPi * u), std::cos(2 * kPi * u), 0); },
      [](float, float) { return glm::vec3(0, 0, 2); });
}

// theta = pi (1 - v): v = 1 is the north pole (z = 1).
Analytic sphere() {
  return grid(
      96, 48,
      [](float u, float v) {
        const float t = kPi * (1 - v), p = 2 * kPi * u;
        return glm::vec3(std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t));
      },
      [](float u, float v) {
        const float t = kPi * (1 - v), p = 2 * kPi * u;
        return glm::vec3(-std::sin(t) * std::sin(p), std::sin(t) * std::cos(p), 0);
      },
      [](float u, float v) {
        const float t = kPi * (1 - v), p = 2 * kPi * u;
        return -glm::vec3(std::cos(t) * std::cos(p), std::cos(t) * std::sin(p), -std::sin(t));
      });
}

// Vertices on the u seam, near the sphere's poles, or on the open rims of the
// cylinder see triangles on one side only: their averaged chords lean by up
// to half a segment. The check is for the surface away from them.
bool awayFromSeamsPolesAndRims(const std::string& what, glm::vec2 uv) {
  if (uv.x < 0.02f || uv.x > 0.98f) return false;
  if (what == "sphere") return uv.y > 0.1f && uv.y < 0.9f;
  return uv.y > 0.01f && uv.y < 0.99f;
}

void expectFramesFollowDerivatives(const Analytic& a, const TangentFramesData& f, const std::string& what) {
  int checked = 0;
  for (std::size_t i = 0; i < a.mesh.positions.size(); ++i) {
    const glm::vec2 uv = a.mesh.uvs[i];
    if (what != "plane" && awayFromSeamsPolesAndRims(what, uv) == false) continue;
    ASSERT_LT(angleDeg(f.dU[i], a.dPdu[i]), 0.5) << what << " dU at uv " << uv.x << "," << uv.y;
    ASSERT_LT(angleDeg(f.dV[i], a.dPdv[i]), 0.5) << what << " dV at uv " << uv.x << "," << uv.y;
    ++checked;
  }
  EXPECT_GT(checked, 50) << what;
}

void expectUnitAndFinite(const TangentFramesData& f, const std::string& what) {
  for (std::size_t i = 0; i < f.dU.size(); ++i)
    for (const glm::vec3& v : {f.dU[i], f.dV[i], f.normal[i]}) {
      ASSERT_TRUE(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z)) << what << " vertex " << i;
      ASSERT_NEAR(glm::length(v), 1.0f, 1e-4f) << what << " vertex " << i;
    }
}

std::string loadError(const std::filesystem::path& p) {
  try {
    loadMeshFile(p, {});
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST(TangentBake, BothBasesFollowTheAnalyticDerivatives) {
  const std::vector<std::pair<std::string, Analytic>> meshes = {{"plane", plane()}, {"cylinder", cylinder()}, {"sphere", sphere()}};
  for (const auto& [name, a] : meshes) {
    const TangentFramesData paper = bakePaperFrames(a.mesh), standard = bakeStandardFrames(a.mesh);
    expectFramesFollowDerivatives(a, paper, name);
    expectFramesFollowDerivatives(a, standard, name);
    expectUnitAndFinite(paper, name);
    expectUnitAndFinite(standard, name);
    // On these orthogonal layouts the two bases agree.
    for (std::size_t i = 0; i < a.mesh.positions.size(); i += 7) {
      if (name != "plane" && !awayFromSeamsPolesAndRims(name, a.mesh.uvs[i])) continue;
      EXPECT_LT(angleDeg(paper.dU[i], standard.dU[i]), 0.5) << name;
      EXPECT_LT(angleDeg(paper.normal[i], standard.normal[i]), 0.5) << name;
    }
  }
}

TEST(TangentBake, PlaneGivesTheAxesWithTheirSigns) {
  // Scaling u by 2 halves dP/du's length but not its direction; the frames
  // are normalised, so a wrong sign or swapped axis is what the check catches:
  // the bake must give +x for x = 2u, not -x.
  const Analytic a = plane();
  const TangentFramesData f = bakePaperFrames(a.mesh);
  EXPECT_GT(f.dU[5].x, 0.99f);
  EXPECT_GT(f.dV[5].y, 0.99f);
  EXPECT_GT(f.normal[5].z, 0.99f);
}

TEST(TangentBake, MirroredUvsGetNegativeHandednessAndOutwardNormals) {
  // Left half mapped normally, right half mirrored in u (split vertices at the seam).
  MeshData m;
  auto quad = [&](float x0, float x1, float u0, float u1) {
    const unsigned b = static_cast<unsigned>(m.positions.size());
    m.positions = {m.positions.begin(), m.positions.end()};
    for (auto [x, u, y] : {std::tuple{x0, u0, 0.f}, {x1, u1, 0.f}, {x1, u1, 1.f}, {x0, u0, 1.f}}) {
      m.positions.emplace_back(x, y, 0);
      m.uvs.emplace_back(u, y);
      m.normals.emplace_back(0, 0, 1);
    }
    m.triangles.emplace_back(b, b + 1, b + 2);
    m.triangles.emplace_back(b, b + 2, b + 3);
  };
  quad(0, 1, 0.0f, 0.5f);
  quad(1, 2, 0.5f, 0.0f);  // mirrored
  for (const TangentFramesData& f : {bakePaperFrames(m), bakeStandardFrames(m)}) {
    EXPECT_EQ(f.handedness[0], 1.0f) << f.basis;
    EXPECT_EQ(f.handedness[4], -1.0f) << f.basis;
    EXPECT_GT(f.dU[0].x, 0.99f) << f.basis;
    EXPECT_LT(f.dU[4].x, -0.99f) << f.basis << ": u grows toward -x on the mirrored half";
    EXPECT_GT(f.normal[4].z, 0.99f) << f.basis << ": the normal still points out";
    EXPECT_GT(f.dV[4].y, 0.99f) << f.basis;
  }
}

TEST(TangentBake, DegenerateUvTrianglesAreSkipped) {
  Analytic a = plane();
  const TangentFramesData before = bakePaperFrames(a.mesh);
  // A sliver with all three UVs equal, through vertex 0.
  a.mesh.positions.push_back({5, 5, 5});
  a.mesh.uvs.push_back(a.mesh.uvs[0]);
  a.mesh.normals.push_back({0, 0, 1});
  a.mesh.uvs[1] = a.mesh.uvs[0];
  a.mesh.triangles.emplace_back(0, 1, static_cast<unsigned>(a.mesh.positions.size() - 1));
  const TangentFramesData after = bakePaperFrames(a.mesh);
  expectUnitAndFinite(after, "with a degenerate triangle");
  EXPECT_LT(angleDeg(after.dU[50], before.dU[50]), 1e-3);
}

TEST(LoadMesh, RealHeadsLoadWithFiniteUnitFrames) {
  SKG_REQUIRE_SHARED_DATA("heads");
  const MeshData lee = loadMeshFile(test::sharedData() / "heads/LeePerrySmith/LeePerrySmith.glb", {});
  EXPECT_GT(lee.positions.size(), 9000u);
  EXPECT_GT(lee.triangles.size(), 17000u);
  const MeshData face = loadMeshFile(test::sharedData() / "heads/canonical_face/canonical_face_model.obj", {});
  EXPECT_EQ(face.triangles.size(), 898u);
  for (const glm::vec3& n : face.normals) ASSERT_NEAR(glm::length(n), 1.0f, 1e-4f) << "normals are computed when absent";
  for (const MeshData* m : {&lee, &face}) {
    expectUnitAndFinite(bakePaperFrames(*m), "paper");
    expectUnitAndFinite(bakeStandardFrames(*m), "standard");
  }
  MeshLoadOptions o;
  o.centre = true;
  o.scale = 2.0f;
  const MeshData centred = loadMeshFile(test::sharedData() / "heads/LeePerrySmith/LeePerrySmith.glb", o);
  glm::vec3 lo(1e9f), hi(-1e9f);
  for (const auto& p : centred.positions) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  EXPECT_LT(glm::length(lo + hi), 1e-3f * glm::length(hi - lo));
}

TEST(LoadMesh, BadFilesGetMessagesNamingTheFile) {
  test::TempDir dir;
  std::ofstream(dir / "nouv.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  std::ofstream(dir / "lines.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\n";
  std::ofstream(dir / "nan.obj") << "v 0 0 0\nv 1 0 0\nv 0 nan 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n";
  std::ofstream(dir / "junk.glb") << "definitely not a mesh";
  std::string why = loadError(dir / "nouv.obj");
  EXPECT_NE(why.find("nouv.obj"), std::string::npos) << why;
  EXPECT_NE(why.find("no UV"), std::string::npos) << why;
  why = loadError(dir / "lines.obj");
  EXPECT_NE(why.find("no triangles"), std::string::npos) << why;
  why = loadError(dir / "nan.obj");
  EXPECT_NE(why.find("non-finite"), std::string::npos) << why;
  why = loadError(dir / "junk.glb");
  EXPECT_NE(why.find("junk.glb: cannot read"), std::string::npos) << why;
  EXPECT_NE(loadError(dir / "absent.obj").find("no such file"), std::string::npos);
}

TEST(LoadMesh, APlyHeaderThatDeclaresMoreThanTheFileHoldsIsRefusedAtOnce) {
  test::TempDir dir;
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  std::ofstream(dir / "huge.ply", std::ios::binary) << header << std::string(4, '\0');
  const std::string why = loadError(dir / "huge.ply");
  EXPECT_NE(why.find("huge.ply: the header declares 2000000000 vertex, 1 face"), std::string::npos) << why;
  EXPECT_NE(why.find("only 4 bytes follow it"), std::string::npos) << why;
  // A count that does not parse, and a header with no end.
  std::ofstream(dir / "neg.ply") << "ply\nformat ascii 1.0\nelement vertex -5\nproperty float x\nend_header\n";
  EXPECT_NE(loadError(dir / "neg.ply").find("no valid count"), std::string::npos);
  std::ofstream(dir / "open.ply") << "ply\nformat ascii 1.0\nelement vertex 3\n" << std::string(70000, 'x');
  EXPECT_NE(loadError(dir / "open.ply").find("no end_header"), std::string::npos);
  // A whole file passes the check and loads.
  std::ofstream(dir / "quad.ply") << "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                                     "property float s\nproperty float t\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
                                     "0 0 0 0 0\n1 0 0 1 0\n1 1 0 1 1\n0 1 0 0 1\n3 0 1 2\n3 0 2 3\n";
  const MeshData quad = loadMeshFile(dir / "quad.ply", {});
  EXPECT_EQ(quad.triangles.size(), 2u);
  // Devices and FIFOs are refused by name, never opened.
  EXPECT_NE(loadError("/dev/zero").find("not a regular file"), std::string::npos);
}

TEST(SaveMesh, GlbTangentSignMakesTheBitangentPointUpTheTexture) {
  // glTF: bitangent = w * cross(N, T), toward +v of the OpenGL-style UV (green
  // up). Checked on the written bytes against dP/dv computed here from each
  // triangle's positions and UVs, independently of the baker.
  const Analytic a = sphere();
  test::TempDir dir;
  writeGltf(dir / "sphere.glb", a.mesh, {});
  const std::string glb = test::readText(dir / "sphere.glb");
  std::uint32_t jsonLength = 0;
  std::memcpy(&jsonLength, glb.data() + 12, 4);
  const auto doc = nlohmann::json::parse(glb.substr(20, jsonLength));
  const std::size_t binStart = 20 + jsonLength + 8;
  const auto& acc = doc["accessors"][doc["meshes"][0]["primitives"][0]["attributes"]["TANGENT"].get<int>()];
  const auto& view = doc["bufferViews"][acc["bufferView"].get<int>()];
  const auto* tangents = reinterpret_cast<const glm::vec4*>(glb.data() + binStart + view["byteOffset"].get<std::size_t>());
  std::vector<glm::vec3> dPdv(a.mesh.positions.size(), glm::vec3(0.0f));
  for (const glm::uvec3& t : a.mesh.triangles) {
    const glm::vec3 e1 = a.mesh.positions[t.y] - a.mesh.positions[t.x], e2 = a.mesh.positions[t.z] - a.mesh.positions[t.x];
    const glm::vec2 d1 = a.mesh.uvs[t.y] - a.mesh.uvs[t.x], d2 = a.mesh.uvs[t.z] - a.mesh.uvs[t.x];
    const float det = d1.x * d2.y - d2.x * d1.y;
    if (std::abs(det) < 1e-12f) continue;
    const glm::vec3 v = (e2 * d1.x - e1 * d2.x) / det;  // dP/dv
    for (unsigned c = 0; c < 3; ++c) dPdv[t[c]] += v;
  }
  // The file's vertices are the input's, split where MikkTSpace gave a vertex two tangents.
  const TangentMesh written = withMikkTSpaceTangents(a.mesh);
  ASSERT_EQ(acc["count"].get<std::size_t>(), written.sourceVertex.size());
  int agree = 0, total = 0;
  for (std::size_t w = 0; w < written.sourceVertex.size(); ++w) {
    const glm::vec4 T = tangents[w];
    const std::size_t i = written.sourceVertex[w];
    ASSERT_TRUE(T.w == 1.0f || T.w == -1.0f) << "w is a sign";
    ASSERT_NEAR(glm::length(glm::vec3(T)), 1.0f, 1e-4f) << "glTF tangents are unit vectors";
    // The analytic sphere's pole vertices have no normal (dP/du vanishes there).
    const glm::vec3 N = a.mesh.normals[i];
    if (!std::isfinite(N.x) || glm::length(dPdv[i]) < 1e-6f) continue;
    const glm::vec3 bitangent = T.w * glm::cross(N, glm::vec3(T));
    ++total;
    agree += glm::dot(bitangent, dPdv[i]) > 0.0f;
  }
  ASSERT_GT(total, 100);
  EXPECT_EQ(agree, total) << "w * cross(N, T) must point along dP/dv on every vertex";
}

TEST(SaveMesh, GlbRoundTripsThroughAssimp) {
  const Analytic a = sphere();
  test::TempDir dir;
  writeGltf(dir / "sphere.glb", a.mesh, {});
  const TangentMesh expected = withMikkTSpaceTangents(a.mesh);
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile((dir / "sphere.glb").string(), aiProcess_ValidateDataStructure);
  ASSERT_TRUE(scene) << importer.GetErrorString();
  ASSERT_EQ(scene->mNumMeshes, 1u);
  const aiMesh* m = scene->mMeshes[0];
  ASSERT_EQ(m->mNumVertices, expected.mesh.positions.size());
  ASSERT_TRUE(m->HasTangentsAndBitangents());
  for (unsigned i = 0; i < m->mNumVertices; i += 11) {
    EXPECT_NEAR(m->mVertices[i].z, expected.mesh.positions[i].z, 1e-6f);
    EXPECT_NEAR(m->mTextureCoords[0][i].y, expected.mesh.uvs[i].y, 1e-6f) << "V survives the glTF flip and Assimp's flip back";
    EXPECT_NEAR(m->mTangents[i].x, expected.tangents[i].x, 1e-5f);
  }
  // And back through our own loader.
  const MeshData back = loadMeshFile(dir / "sphere.glb", {});
  EXPECT_EQ(back.triangles.size(), a.mesh.triangles.size());
}

TEST(LoadMesh, ADamagedPlyIsRefusedBeforeAssimpsPostProcessingCanAbort) {
  // Found by fuzz_mesh_file (tests/fuzz/regressions/mesh-ply-faces-past-vertices):
  // an unknown property line leaves the vertices without z, and the faces'
  // indices run past them; Assimp 5.2's post-processing aborted the process.
  test::TempDir dir;
  std::ofstream(dir / "damaged.ply", std::ios::binary)
      << "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperTy float z\nproperty float s\n"
         "p\xff\xff\xff\xff\xff\xffrop.rty float t\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n"
         "0 0 0 0 0\n1 0 0  0 1 1\n0 1 0 0 1\n3 0 1 2\x0e" "300 2 3\n";
  const std::string why = loadError(dir / "damaged.ply");
  EXPECT_NE(why.find("damaged.ply"), std::string::npos) << why;
  // The same check on a whole file passes: the quad still loads.
  std::ofstream(dir / "quad.obj") << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\n";
  EXPECT_EQ(loadMeshFile(dir / "quad.obj", {}).triangles.size(), 2u);
}

TEST(LoadMesh, APlyHeaderIsCheckedWhateverTheFileIsNamed) {
  // Assimp sniffs a file's content when its extension's importer declines it;
  // a damaged PLY named .glb kept its PLY reader busy for minutes
  // (tests/fuzz/regressions/mesh-ply-content-named-glb-hang).
  test::TempDir dir;
  std::ofstream(dir / "renamed.glb", std::ios::binary)
      << "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty float x\nproperty float y\nproperty float z\n"
         "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
      << std::string(4, '\0');
  const std::string why = loadError(dir / "renamed.glb");
  EXPECT_NE(why.find("renamed.glb: the header declares 2000000000 vertex"), std::string::npos) << why;
}
