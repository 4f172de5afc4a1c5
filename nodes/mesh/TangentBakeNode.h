#pragma once
#include "graph_runtime/NodeType.h"

namespace skg {
// TangentBake: per-vertex texture-space frames of a mesh.
NodeTypeInfo makeTangentBakeNode();
}  // namespace skg
