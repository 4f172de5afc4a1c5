#pragma once
#include "graph_runtime/NodeType.h"

namespace skg {
// LoadImage: any image file -> Image (float32 linear).
NodeTypeInfo makeLoadImageNode();
}  // namespace skg
