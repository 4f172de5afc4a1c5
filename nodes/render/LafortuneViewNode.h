#pragma once
#include "graph_runtime/NodeType.h"

namespace skg {
// LafortuneView: the bump-mapped head rendered with the measured skin BRDF, headless.
NodeTypeInfo makeLafortuneViewNode();
}  // namespace skg
