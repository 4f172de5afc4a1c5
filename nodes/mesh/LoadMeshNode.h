#pragma once
#include "graph_runtime/NodeType.h"

namespace skg {
// LoadMesh: OBJ, glTF/GLB, FBX, PLY... through Assimp -> Mesh.
NodeTypeInfo makeLoadMeshNode();
}  // namespace skg
