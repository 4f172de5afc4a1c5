// skingraph-mesh-import: imports one mesh file through Assimp and writes it
// to stdout for loadMeshFile (nodes/mesh/MeshImportProcess.h), so that a
// crash of the importer on a damaged file ends this process, not the cook or
// the editor. Usage: skingraph-mesh-import FILE UV_SET SCALE CENTRE FLIP_V
// Exit 0 with the mesh on stdout; 1 with the error (naming FILE) on stderr;
// 2 on a bad command line.
#include <cstdio>
#include <exception>
#include <string>

#include "mesh/MeshFile.h"

int main(int argc, char** argv) {
  if (argc != 6) {
    std::fprintf(stderr, "usage: skingraph-mesh-import FILE UV_SET SCALE CENTRE FLIP_V (run by SkinGraph, not by hand)\n");
    return 2;
  }
  try {
    skg::MeshLoadOptions o;
    o.uvSet = static_cast<unsigned>(std::stoul(argv[2]));
    o.scale = std::stof(argv[3]);
    o.centre = std::string(argv[4]) == "1";
    o.flipV = std::string(argv[5]) == "1";
    skg::writeImportedMesh(1, skg::importMeshInProcess(argv[1], o));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
