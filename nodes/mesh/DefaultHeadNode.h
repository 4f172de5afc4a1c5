#pragma once
#include "graph_runtime/NodeType.h"

namespace skg {
// DefaultHead: the embedded procedural head and its skin-tone albedo.
NodeTypeInfo makeDefaultHeadNode();
}  // namespace skg
