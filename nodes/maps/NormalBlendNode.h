#pragma once
#include "graph_runtime/NodeType.h"

namespace skg {
// NormalBlend: a detail normal map layered over a base normal map (NormalBlend.h).
NodeTypeInfo makeNormalBlendNode();
}  // namespace skg
