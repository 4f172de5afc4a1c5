// libFuzzer: bytes as a mesh file, through loadMeshFile (what LoadMesh
// calls): SkinGraph's PLY header check, Assimp's importer in the
// skingraph-mesh-import child process, then SkinGraph's checks of what came
// back. The first byte picks the extension. The only acceptable failure is
// std::runtime_error naming the file: a crash of Assimp in the child is one.
#include <stdexcept>

#include "FuzzFiles.h"
#include "mesh/MeshFile.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* const kExtensions[] = {".ply", ".obj", ".glb", ".gltf"};
  const auto path = skg::fuzz::scratchFolder() / (std::string("mesh") + kExtensions[data[0] % 4]);
  skg::fuzz::writeBytes(path, data + 1, size - 1);
  try {
    // A hang in the importer is stopped and reported like a crash: well
    // inside libFuzzer's own -timeout, so the run reports it as an error.
    skg::MeshImportLimits limits;
    limits.maxSeconds = 10;
    (void)skg::loadMeshFile(path, {}, limits);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
