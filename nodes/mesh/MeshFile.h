#pragma once
// Reading meshes through Assimp (OBJ, glTF/GLB, FBX, PLY, ...), as plain
// functions on MeshData (writing them is nodes/export: GltfWriter.h, ObjWriter.h).
//
// UV convention: as Assimp delivers them, v up (OpenGL/OBJ): Assimp's glTF 2
// importer already flips glTF's top-left V, so every format arrives alike.

#include <filesystem>

#include "graph_runtime/values/MeshValue.h"
#include "MeshImportProcess.h"
#include "graph_runtime/values/TangentFramesValue.h"

namespace skg {

struct MeshLoadOptions {
  unsigned uvSet = 0;     // which UV channel to keep
  float scale = 1.0f;     // applied after centring
  bool centre = false;    // move the bounding box's centre to the origin
  // v -> 1 - v after import: for assets whose textures were authored with the
  // other UV origin than their file format implies (LeePerrySmith's: design notes).
  bool flipV = false;
};

// All meshes of the scene, with their node transforms applied, triangulated,
// identical vertices joined, normals computed where absent. Throws
// std::runtime_error naming the file: unreadable, no triangles, no UVs (in the
// requested set), non-finite positions, or the importer crashed, ran past the
// time limit or needed more than the memory limit. The import runs in the
// skingraph-mesh-import child process (MeshImportProcess.h) when it is found,
// so Assimp's own crashes on damaged files cannot take SkinGraph down.
MeshData loadMeshFile(const std::filesystem::path& path, const MeshLoadOptions& options, const MeshImportLimits& limits = {});
// The same import in this process (the helper itself, and where no helper is installed).
MeshData importMeshInProcess(const std::filesystem::path& path, const MeshLoadOptions& options);

}  // namespace skg
