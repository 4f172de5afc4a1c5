#include "MeshFile.h"


#include <cmath>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <nlohmann/json.hpp>

#include "MeshImportProcess.h"
#include "PlyHeader.h"
#include "graph_runtime/AtomicFile.h"

namespace skg {
namespace {

void appendNode(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent, unsigned uvSet, MeshData& out, bool& anyUv,
                std::size_t& skippedFaces) {
  const aiMatrix4x4 xf = parent * node->mTransformation;
  aiMatrix3x3 nxf(xf);
  nxf.Inverse().Transpose();
  for (unsigned k = 0; k < node->mNumMeshes; ++k) {
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[k]];
    if (!(mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const bool hasUv = mesh->HasTextureCoords(uvSet);
    anyUv = anyUv || hasUv;
    if (!hasUv) continue;
    const auto base = static_cast<unsigned>(out.positions.size());
    for (unsigned i = 0; i < mesh->mNumVertices; ++i) {
      const aiVector3D p = xf * mesh->mVertices[i];
      aiVector3D n = mesh->HasNormals() ? nxf * mesh->mNormals[i] : aiVector3D(0, 0, 1);
      n.Normalize();
      out.positions.emplace_back(p.x, p.y, p.z);
      out.normals.emplace_back(n.x, n.y, n.z);
      out.uvs.emplace_back(mesh->mTextureCoords[uvSet][i].x, mesh->mTextureCoords[uvSet][i].y);
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) {
        ++skippedFaces;
        continue;
      }
      out.triangles.emplace_back(base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]);
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) appendNode(scene, node->mChildren[c], xf, uvSet, out, anyUv, skippedFaces);
}

bool startsWithPlyMagic(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[3] = {};
  in.read(magic, 3);
  return in.gcount() == 3 && (magic[0] == 'p' || magic[0] == 'P') && (magic[1] == 'l' || magic[1] == 'L') && (magic[2] == 'y' || magic[2] == 'Y');
}

// What the post-processing steps rely on: vertex arrays present and every
// face index inside its mesh's vertices.
void checkImportedMeshes(const aiScene& scene, const std::string& name) {
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh* mesh = scene.mMeshes[m];
    if (!mesh || (mesh->mNumVertices > 0 && !mesh->mVertices))
      throw std::runtime_error(name + ": mesh " + std::to_string(m) + " has no vertex positions");
    if (mesh->mNumFaces > 0 && !mesh->mFaces) throw std::runtime_error(name + ": mesh " + std::to_string(m) + " has no face list");
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices == 0 || !face.mIndices)
        throw std::runtime_error(name + ": mesh " + std::to_string(m) + " face " + std::to_string(f) + " has no vertices");
      for (unsigned k = 0; k < face.mNumIndices; ++k)
        if (face.mIndices[k] >= mesh->mNumVertices)
          throw std::runtime_error(name + ": mesh " + std::to_string(m) + " face " + std::to_string(f) + " uses vertex " +
                                   std::to_string(face.mIndices[k]) + " of " + std::to_string(mesh->mNumVertices));
    }
  }
}

}  // namespace

namespace {

void requireRegularFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw std::runtime_error(path.string() +
                             (std::filesystem::exists(path, ec) ? ": not a regular file (a folder, device, FIFO or socket)" : ": no such file"));
}

}  // namespace

MeshData loadMeshFile(const std::filesystem::path& path, const MeshLoadOptions& o, const MeshImportLimits& limits) {
  requireRegularFile(path);
  const std::filesystem::path importer = meshImporterPath();
  if (importer.empty()) return importMeshInProcess(path, o);
  return importMeshInChildProcess(importer, path, o, limits);
}

MeshData importMeshInProcess(const std::filesystem::path& path, const MeshLoadOptions& o) {
  const std::string name = path.string();
  requireRegularFile(path);
  // Before Assimp allocates for the declared counts. By content, not name:
  // Assimp falls back to sniffing when a file's extension does not match it,
  // and its PLY reader looped for minutes on a damaged header in a ".glb"
  // (found by fuzz_mesh_file).
  if (lowerExtension(path) == ".ply" || startsWithPlyMagic(path)) checkPlyHeader(path);
  Assimp::Importer importer;
  // Meshes of points or lines are skipped below (not removed here: a file of
  // lines only would then read as an empty scene instead of "no triangles").
  // Import and validate first, post-process after: Assimp 5.2's steps assume
  // well-formed data and abort the process on what a damaged file gives them
  // (a PLY whose face indices run past its vertices, found by fuzz_mesh_file).
  const aiScene* scene = importer.ReadFile(name, aiProcess_ValidateDataStructure);
  if (!scene || !scene->mRootNode) throw std::runtime_error(name + ": cannot read the mesh (" + importer.GetErrorString() + ")");
  checkImportedMeshes(*scene, name);
  scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_GenSmoothNormals |
                                       aiProcess_SortByPType | aiProcess_ValidateDataStructure);
  if (!scene || !scene->mRootNode) throw std::runtime_error(name + ": cannot read the mesh (" + importer.GetErrorString() + ")");
  MeshData out;
  bool anyUv = false;
  std::size_t skipped = 0;
  appendNode(scene, scene->mRootNode, aiMatrix4x4(), o.uvSet, out, anyUv, skipped);
  if (out.triangles.empty() && !anyUv) {
    bool anyTriangles = false;
    for (unsigned i = 0; i < scene->mNumMeshes; ++i) anyTriangles = anyTriangles || (scene->mMeshes[i]->mPrimitiveTypes & aiPrimitiveType_TRIANGLE);
    if (!anyTriangles) throw std::runtime_error(name + ": the file has no triangles (points or lines only)");
    throw std::runtime_error(name + ": no UV coordinates" + (o.uvSet ? " in UV set " + std::to_string(o.uvSet) : std::string()) +
                             ": a skin map needs a UV layout");
  }
  if (out.triangles.empty()) throw std::runtime_error(name + ": the file has no triangles");
  for (std::size_t i = 0; i < out.positions.size(); ++i) {
    const glm::vec3& p = out.positions[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw std::runtime_error(name + ": vertex " + std::to_string(i) + " has a non-finite position");
    if (!std::isfinite(out.uvs[i].x) || !std::isfinite(out.uvs[i].y))
      throw std::runtime_error(name + ": vertex " + std::to_string(i) + " has a non-finite UV");
  }
  if (o.centre) {
    const glm::vec3 c = meshBounds(out.positions).centre();
    for (auto& p : out.positions) p -= c;
  }
  if (o.scale != 1.0f)
    for (auto& p : out.positions) p *= o.scale;
  if (o.flipV)
    for (auto& t : out.uvs) t.y = 1.0f - t.y;
  return out;
}

}  // namespace skg
