#pragma once
#include "graph_runtime/NodeType.h"

namespace skg {
// Resize (ImageOps.h).
NodeTypeInfo makeResizeNode();
}  // namespace skg
