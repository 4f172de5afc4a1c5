#pragma once
#include "graph_runtime/NodeType.h"

namespace skg {
// SaveMesh (sink): the mesh and its frames as a glTF 2.0 binary.
NodeTypeInfo makeSaveMeshNode();
}  // namespace skg
