#pragma once
#include "graph_runtime/NodeType.h"

namespace skg {
// LoadNormalMap: an encoded (n+1)/2 or raw float normal map file -> NormalMap.
NodeTypeInfo makeLoadNormalMapNode();
}  // namespace skg
