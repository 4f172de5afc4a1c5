#pragma once
#include "graph_runtime/NodeType.h"

namespace skg {
// NormalStrength: scales a normal map's slopes.
NodeTypeInfo makeNormalStrengthNode();
}  // namespace skg
