// nodes/export: the glTF material fit, and the written glTF / OBJ files
// checked by the Khronos glTF-Validator and read back.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstring>
#include <filesystem>
#include <optional>

#include "MikkTSpaceReference.h"
#include "BuiltinNodes.h"
#include "export/GltfSpecularFit.h"
#include "graph_runtime/GraphFile.h"
#include "graph_runtime/NodeRegistry.h"
#include "export/GltfWriter.h"
#include "export/ObjWriter.h"
#include "export/TangentSpaceBake.h"
#include "graph_runtime/TileGrid.h"
#include "io/ImageFile.h"
#include "mesh/DefaultHead.h"
#include "mesh/MeshFile.h"
#include "mesh/TangentBake.h"
#include "support/GltfValidator.h"
#include "support/TestPaths.h"

using namespace skg;

TEST(GltfSpecularFit, RecoversAKnownGltfMaterial) {
  const GltfSpecularFit fit = fitGltfSpecularTo(
      [](const glm::dvec3& l, const glm::dvec3& v) { return gltfDielectricSpecular(0.42, 0.6, l, v); });
  EXPECT_NEAR(fit.roughness, 0.42, 0.003);
  EXPECT_NEAR(fit.specularFactor, 0.6, 0.01);
  EXPECT_LT(fit.relativeRmsError, 0.01);
}

TEST(GltfSpecularFit, GltfSpecularAtNormalIncidenceIsNearF0AndConservesEnergy) {
  // A smooth dielectric reflects about F0 = 4 % head-on; no roughness reflects more than it receives.
  const GltfSpecularFit smooth = fitGltfSpecularTo(
      [](const glm::dvec3& l, const glm::dvec3& v) { return gltfDielectricSpecular(0.1, 1.0, l, v); });
  EXPECT_NEAR(smooth.albedoGltf[0], 0.04, 0.006);
  for (double r : {0.05, 0.3, 0.6, 1.0}) {
    const GltfSpecularFit f = fitGltfSpecularTo([r](const glm::dvec3& l, const glm::dvec3& v) { return gltfDielectricSpecular(r, 1.0, l, v); });
    for (double a : f.albedoGltf) EXPECT_LT(a, 1.0);
  }
}

TEST(GltfSpecularFit, MeasuredSkinLobes) {
  const GltfSpecularFit fit = fitGltfSpecular(LafortuneBrdf::measuredSkin());
  std::cout << "skin: roughness " << fit.roughness << ", specular " << fit.specularFactor << ", relative RMS error "
            << fit.relativeRmsError << "\n  albedo at 0/30/60/80 deg: lobes";
  for (double a : fit.albedoLafortune) std::cout << " " << a;
  std::cout << "; glTF";
  for (double a : fit.albedoGltf) std::cout << " " << a;
  std::cout << "\n";
  // The fit must beat glTF's defaults (roughness 1, factor 1) and a mid roughness by a wide margin.
  const auto errorOf = [](double r, double s) {
    const LafortuneBrdf skin = LafortuneBrdf::measuredSkin();
    const GltfSpecularFit ref = fitGltfSpecularTo([&](const glm::dvec3& l, const glm::dvec3& v) {
      const glm::vec3 f = lafortuneSpecular(skin, glm::vec3(l), glm::vec3(v), glm::vec3(0, 0, 1));
      return (f.r + f.g + f.b) / 3.0 - gltfDielectricSpecular(r, s, l, v);
    });
    return ref.albedoLafortune;  // the residual's albedo per viewer angle
  };
  const auto residualFit = errorOf(fit.roughness, fit.specularFactor), residualDefault = errorOf(1.0, 1.0);
  for (int k = 0; k < 4; ++k) EXPECT_LT(std::abs(residualFit[k]), std::abs(residualDefault[k]) + 1e-3) << k;
  // Skin's measured specular: about 2-3 % head-on, ~20 % near grazing (design notes).
  EXPECT_NEAR(fit.albedoLafortune[0], 0.025, 0.015);
  EXPECT_GT(fit.albedoGltf[3], fit.albedoGltf[0]);
}

// ---------------------------------------------------------------------------
// Written files, checked by a real client (the Khronos glTF-Validator through
// Debian's nodejs) and read back.

namespace {

namespace fs = std::filesystem;

// A .glb's JSON and binary chunk, and its accessors as floats/indices.
struct Glb {
  nlohmann::json doc;
  std::string bin;
  template <class T>
  std::vector<T> accessor(std::size_t index) const {
    const auto& acc = doc["accessors"][index];
    const auto& view = doc["bufferViews"][acc["bufferView"].get<std::size_t>()];
    const std::size_t offset = view.value("byteOffset", std::size_t{0}), count = acc["count"].get<std::size_t>();
    std::vector<T> out(count);
    std::memcpy(out.data(), bin.data() + offset, count * sizeof(T));
    return out;
  }
  std::size_t attribute(const char* name) const { return doc["meshes"][0]["primitives"][0]["attributes"][name].get<std::size_t>(); }
};

Glb readGlb(const fs::path& path) {
  const std::string bytes = test::readText(path);
  Glb g;
  std::uint32_t jsonLength = 0, binLength = 0;
  std::memcpy(&jsonLength, bytes.data() + 12, 4);
  g.doc = nlohmann::json::parse(bytes.substr(20, jsonLength));
  std::memcpy(&binLength, bytes.data() + 20 + jsonLength, 4);
  g.bin = bytes.substr(20 + jsonLength + 8, binLength);
  return g;
}

// A texture-space detail map with structure in both directions.
cv::Mat ripples(int w, int h) {
  cv::Mat n(h, w, CV_32FC3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const cv::Vec3f v(0.3f * std::sin(0.2f * x), 0.2f * std::cos(0.15f * y), 1.0f);
      n.at<cv::Vec3f>(y, x) = v / std::sqrt(v.dot(v));
    }
  return n;
}

GltfMaterialSpec headMaterial(const MeshData& head, int w, int h) {
  GltfMaterialSpec m;
  m.baseColor = makeHeadAlbedo(w, h, 3);
  m.normal = bakeTangentSpaceNormals(withMikkTSpaceTangents(head), bakePaperFrames(head), ripples(w, h), {}).normals;
  const GltfSpecularFit fit = fitGltfSpecular(LafortuneBrdf::measuredSkin());
  m.roughness = fit.roughness;
  m.specularFactor = fit.specularFactor;
  return m;
}

// The file's mesh (UVs back to v up) and its per-corner tangents.
std::pair<MeshData, std::vector<glm::vec4>> meshAndCornerTangents(const Glb& g) {
  MeshData m;
  m.positions = g.accessor<glm::vec3>(g.attribute("POSITION"));
  m.normals = g.accessor<glm::vec3>(g.attribute("NORMAL"));
  m.uvs = g.accessor<glm::vec2>(g.attribute("TEXCOORD_0"));
  for (auto& t : m.uvs) t.y = 1.0f - t.y;
  const std::vector<glm::vec4> tangents = g.accessor<glm::vec4>(g.attribute("TANGENT"));
  const std::vector<std::uint32_t> idx = g.accessor<std::uint32_t>(g.doc["meshes"][0]["primitives"][0]["indices"].get<std::size_t>());
  std::vector<glm::vec4> corners;
  for (std::size_t i = 0; i + 2 < idx.size(); i += 3) {
    m.triangles.emplace_back(idx[i], idx[i + 1], idx[i + 2]);
    for (int k = 0; k < 3; ++k) corners.push_back(tangents[idx[i + k]]);
  }
  return {m, corners};
}

}  // namespace

TEST(GltfExport, DefaultHeadGlbWithItsMaterialPassesTheKhronosValidator) {
  const MeshData head = makeDefaultHead();
  test::TempDir dir;
  const GltfMaterialSpec material = headMaterial(head, 512, 256);
  const auto files = writeGltf(dir / "head.glb", head, material);
  ASSERT_EQ(files.size(), 1u);
  const Glb g = readGlb(dir / "head.glb");
  const auto& mat = g.doc["materials"][0];
  EXPECT_EQ(mat["pbrMetallicRoughness"]["metallicFactor"], 0.0);
  EXPECT_NEAR(mat["pbrMetallicRoughness"]["roughnessFactor"].get<double>(), material.roughness, 1e-6);
  EXPECT_TRUE(mat["pbrMetallicRoughness"].contains("baseColorTexture"));
  EXPECT_TRUE(mat.contains("normalTexture"));
  ASSERT_EQ(g.doc["images"].size(), 2u);
  for (const auto& image : g.doc["images"]) EXPECT_EQ(image["mimeType"], "image/png");
  SKG_EXPECT_VALID_GLTF(dir / "head.glb");
}

TEST(GltfExport, GltfWithExternalBufferAndImagesPassesTheKhronosValidator) {
  const MeshData head = makeDefaultHead();
  test::TempDir dir;
  GltfMaterialSpec material = headMaterial(head, 256, 128);
  material.specularFactor = 0.5f;  // KHR_materials_specular is written below 1
  const auto files = writeGltf(dir / "head.gltf", head, material);
  ASSERT_EQ(files.size(), 4u);
  for (const char* name : {"head.gltf", "head.bin", "head_basecolor.png", "head_normal.png"}) EXPECT_TRUE(fs::exists(dir / name)) << name;
  const auto doc = nlohmann::json::parse(test::readText(dir / "head.gltf"));
  EXPECT_EQ(doc["extensionsUsed"][0], "KHR_materials_specular");
  EXPECT_EQ(doc["materials"][0]["extensions"]["KHR_materials_specular"]["specularFactor"], 0.5);
  SKG_EXPECT_VALID_GLTF(dir / "head.gltf");
}

TEST(GltfExport, FileTangentsAreMikkTSpaceWithTheGltfSignOnTheDefaultHead) {
  test::TempDir dir;
  writeGltf(dir / "head.glb", makeDefaultHead(), {});
  const auto [mesh, corners] = meshAndCornerTangents(readGlb(dir / "head.glb"));
  const test::MikkAgreement a = test::compareMikk(mesh, corners);
  EXPECT_LE(a.meanAngleDeg, 0.5);
  EXPECT_EQ(a.signAgreement, 1.0);
}

TEST(GltfExport, FileTangentsAreMikkTSpaceWithTheGltfSignOnLeePerrySmithsMirroredUvs) {
  SKG_REQUIRE_SHARED_DATA("heads/LeePerrySmith/LeePerrySmith.glb");
  MeshLoadOptions o;
  o.flipV = true;
  const MeshData lee = loadMeshFile(test::sharedData() / "heads/LeePerrySmith/LeePerrySmith.glb", o);
  test::TempDir dir;
  writeGltf(dir / "lee.glb", lee, {});
  const auto [mesh, corners] = meshAndCornerTangents(readGlb(dir / "lee.glb"));
  EXPECT_GT(mesh.positions.size(), lee.positions.size()) << "mirror-seam vertices are split";
  const test::MikkAgreement a = test::compareMikk(mesh, corners);
  std::cout << "LeePerrySmith GLB: " << a.corners << " corners (" << a.mirrored << " mirrored), mean " << a.meanAngleDeg
            << " deg, sign " << 100 * a.signAgreement << " %\n";
  EXPECT_LE(a.meanAngleDeg, 0.5);
  EXPECT_EQ(a.signAgreement, 1.0);
  EXPECT_GT(a.mirrored, 1000u);
  SKG_EXPECT_VALID_GLTF(dir / "lee.glb");
}

TEST(ObjExport, WritesObjMtlAndMapsThatAssimpReadsBack) {
  const MeshData head = makeDefaultHead();
  test::TempDir dir;
  const auto files = writeObj(dir / "head.obj", head, headMaterial(head, 256, 128));
  ASSERT_EQ(files.size(), 4u);
  const std::string mtl = test::readText(dir / "head.mtl");
  EXPECT_NE(mtl.find("map_Kd head_basecolor.png"), std::string::npos) << mtl;
  EXPECT_NE(mtl.find("norm head_normal.png"), std::string::npos) << mtl;
  EXPECT_NE(mtl.find("Pr 0."), std::string::npos) << mtl;
  const MeshData back = loadMeshFile(dir / "head.obj", {});
  EXPECT_EQ(back.triangles.size(), head.triangles.size());
  EXPECT_EQ(back.positions.size(), head.positions.size());
  double maxUv = 0;
  for (std::size_t f = 0; f < head.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k)
      maxUv = std::max<double>(maxUv, glm::length(back.uvs[back.triangles[f][k]] - head.uvs[head.triangles[f][k]]));
  EXPECT_LT(maxUv, 1e-6) << "OBJ keeps v up, as in memory";
  ImageReadInfo info;
  readImageFile(dir / "head_normal.png", ColorSpace::Linear, &info);
  EXPECT_EQ(info.fileBits, 16);
}

// ---------------------------------------------------------------------------
// Blender (Debian's `blender`, headless) imports the written GLB with its own
// glTF importer and computes its own MikkTSpace tangents: ours must agree.

namespace {

struct BlenderAgreement {
  double meanAngleDeg = 0, maxAngleDeg = 0, signAgreement = 0;
  std::size_t corners = 0, mirrored = 0;
};

std::optional<BlenderAgreement> compareWithBlender(const fs::path& glb, const fs::path& work) {
  if (test::runCommand("command -v blender >/dev/null 2>&1").exitCode != 0) return std::nullopt;
  const fs::path script = test::fixtures().parent_path() / "nodes/blender_loop_tangents.py";
  const fs::path json = work / "blender.json";
  const test::CommandResult r =
      test::runCommand("blender -b --factory-startup --python '" + script.string() + "' -- '" + glb.string() + "' '" + json.string() + "' 2>&1");
  if (r.exitCode != 0 || !fs::exists(json)) {
    ADD_FAILURE() << "Blender did not import " << glb << ":\n" << r.output;
    return BlenderAgreement{};
  }
  const auto doc = nlohmann::json::parse(test::readText(json));
  const auto [mesh, corners] = meshAndCornerTangents(readGlb(glb));
  const auto& faces = doc["faces"];
  EXPECT_EQ(faces.size(), mesh.triangles.size()) << "Blender keeps every triangle";
  BlenderAgreement a;
  std::size_t signs = 0;
  for (std::size_t f = 0; f < std::min(faces.size(), mesh.triangles.size()); ++f)
    for (const auto& c : faces[f]) {
      const glm::vec3 p(c["p"][0].get<float>(), c["p"][1].get<float>(), c["p"][2].get<float>());
      int k = 0;  // the corner of our triangle at this position
      for (int j = 1; j < 3; ++j)
        if (glm::length(mesh.positions[mesh.triangles[f][j]] - p) < glm::length(mesh.positions[mesh.triangles[f][k]] - p)) k = j;
      const glm::dvec3 theirs(c["t"][0].get<double>(), c["t"][1].get<double>(), c["t"][2].get<double>());
      const glm::vec4 ours = corners[f * 3 + k];
      const glm::dvec3 t{glm::vec3(ours)};
      const double deg = std::atan2(glm::length(glm::cross(t, theirs)), glm::dot(t, theirs)) * 180.0 / M_PI;
      a.meanAngleDeg += deg;
      a.maxAngleDeg = std::max(a.maxAngleDeg, deg);
      signs += (ours.w > 0) == (c["sign"].get<double>() > 0);
      a.mirrored += c["sign"].get<double>() < 0;
      ++a.corners;
    }
  a.meanAngleDeg /= double(std::max<std::size_t>(a.corners, 1));
  a.signAgreement = double(signs) / double(std::max<std::size_t>(a.corners, 1));
  return a;
}

#define SKG_EXPECT_BLENDER_AGREES(glb, work, what)                                                                   \
  do {                                                                                                               \
    const auto b = compareWithBlender(glb, work);                                                                    \
    if (!b) GTEST_SKIP() << "Debian's blender is not installed (scripts/install-deps.sh installs it)";              \
    std::cout << what << " in Blender 3.4: " << b->corners << " corners (" << b->mirrored << " mirrored), mean "   \
              << b->meanAngleDeg << " deg, max " << b->maxAngleDeg << " deg, sign " << 100 * b->signAgreement << " %\n"; \
    EXPECT_GT(b->corners, 1000u);                                                                                    \
    EXPECT_LE(b->meanAngleDeg, 0.5);                                                                                 \
    EXPECT_EQ(b->signAgreement, 1.0);                                                                                \
  } while (0)

}  // namespace

TEST(BlenderImport, DefaultHeadTangentsAgreeWithBlendersMikkTSpace) {
  test::TempDir dir;
  writeGltf(dir / "head.glb", makeDefaultHead(), {});
  SKG_EXPECT_BLENDER_AGREES(dir / "head.glb", dir.path(), "default head");
}

TEST(BlenderImport, LeePerrySmithTangentsAgreeWithBlendersMikkTSpaceOnMirroredUvs) {
  SKG_REQUIRE_SHARED_DATA("heads/LeePerrySmith/LeePerrySmith.glb");
  MeshLoadOptions o;
  o.flipV = true;
  test::TempDir dir;
  writeGltf(dir / "lee.glb", loadMeshFile(test::sharedData() / "heads/LeePerrySmith/LeePerrySmith.glb", o), {});
  SKG_EXPECT_BLENDER_AGREES(dir / "lee.glb", dir.path(), "LeePerrySmith");
}

TEST(SaveMesh, AVersion1GraphWithItsFramesLinkStillOpensAndTheLinkIsDropped) {
  NodeRegistry registry;
  registerBuiltinNodes(registry);
  const auto doc = nlohmann::json::parse(R"({"format":"skingraph","version":2,"nodes":[
    {"id":"head","type":"DefaultHead","type_version":1,"params":{}},
    {"id":"bake","type":"TangentBake","type_version":1,"params":{}},
    {"id":"save","type":"SaveMesh","type_version":1,"params":{"path":"head.glb"}}],
    "links":[{"from":"head.mesh","to":"bake.mesh"},{"from":"bake.mesh","to":"save.mesh"},{"from":"bake.frames","to":"save.frames"}]})");
  const Graph g = graphFromJson(doc, registry, "old.json");
  const auto& inputs = g.nodes().at("save").inputs;
  ASSERT_EQ(inputs.size(), 1u);
  EXPECT_EQ(inputs[0].toPort, "mesh");
  // An input that never existed is still an error.
  auto bad = doc;
  bad["links"][2]["to"] = "save.tangents";
  EXPECT_THROW(graphFromJson(bad, registry, "bad.json"), std::exception);
}

TEST(TangentSpaceBake, TileByTileGivesTheWholeMapsTexels) {
  // Every 64-texel tile baked in its window (TangentSpaceBakeNode's
  // incremental path) against the whole map in one piece, to the bit, with
  // padding that reaches across tiles.
  const MeshData head = makeDefaultHead();
  const TangentMesh mesh = withMikkTSpaceTangents(head);
  const TangentFramesData paper = bakePaperFrames(head);
  const cv::Mat detail = ripples(600, 300);
  TangentSpaceBakeOptions o;
  o.padding = 12;
  const TangentSpaceBakeResult whole = bakeTangentSpaceNormals(mesh, paper, detail, o);
  const TileGrid grid{detail.size(), 64};
  const auto bins = trianglesByTile(mesh, detail.size(), grid.tile, bakeTileHalo(o) + 1);
  cv::Mat normals(detail.size(), CV_32FC3), coverage(detail.size(), CV_8UC1);
  for (std::size_t t = 0; t < bins.size(); ++t) {
    const cv::Rect rect = grid.rect(static_cast<int>(t));
    const TangentSpaceBakeResult part = bakeTangentSpaceTile(mesh, paper, detail, o, rect, bins[t]);
    part.normals.copyTo(normals(rect));
    part.coverage.copyTo(coverage(rect));
  }
  EXPECT_EQ(std::memcmp(normals.data, whole.normals.data, normals.total() * normals.elemSize()), 0);
  EXPECT_EQ(cv::countNonZero(coverage != whole.coverage), 0);
  EXPECT_GT(cv::countNonZero(whole.coverage == 128), 1000) << "the padding is exercised";
}
