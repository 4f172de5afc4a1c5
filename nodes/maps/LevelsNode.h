#pragma once
#include "graph_runtime/NodeType.h"

namespace skg {
// Levels (ImageOps.h).
NodeTypeInfo makeLevelsNode();
}  // namespace skg
