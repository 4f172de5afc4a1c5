#pragma once
#include "graph_runtime/NodeType.h"

namespace skg {
// Flatten: removes a curved mold's low-frequency shape from a normal map.
NodeTypeInfo makeFlattenNode();
}  // namespace skg
