#pragma once
// Mesh import in a child process. Assimp 5.2 corrupts its heap or crashes on
// some damaged files (fuzz_mesh_file found an OBJ named .gltf that does, and
// a SEGV it could not reproduce, docs/reliability.md); in SkinGraph's own
// process that would take the cook or the editor, and the artist's unsaved
// graph, down with it. So loadMeshFile runs the import in
// `skingraph-mesh-import` (app/meshimport), which writes the mesh to a pipe in
// MeshValue's binary form:
// - a crash or a signal in the importer becomes an error naming the file;
// - the child is killed past the time limit or when the cook is cancelled;
// - its output is read with a byte bound (the memory limit) and checked by
//   the same reader the disk cache uses, so a short or corrupt reply is an error.

#include <filesystem>
#include <functional>

#include "graph_runtime/values/MeshValue.h"

namespace skg {

struct MeshLoadOptions;

struct MeshImportLimits {
  double maxSeconds = 600.0;
  double maxBytes = 0.0;          // 0: graph_runtime/CostLimits.h's defaultMaxBytes()
  std::function<void()> poll;     // called every ~50 ms; may throw (cancellation) to stop the import
};

// The helper: $SKINGRAPH_MESH_IMPORTER, else skingraph-mesh-import beside this
// executable, else the build tree's; empty when none exists.
std::filesystem::path meshImporterPath();

MeshData importMeshInChildProcess(const std::filesystem::path& importer, const std::filesystem::path& mesh,
                                  const MeshLoadOptions& options, const MeshImportLimits& limits);

// The helper's side: writes `mesh` to `fd` as importMeshInChildProcess reads it.
void writeImportedMesh(int fd, const MeshData& mesh);

}  // namespace skg
