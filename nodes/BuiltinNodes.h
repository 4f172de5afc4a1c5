#pragma once
#include "graph_runtime/NodeRegistry.h"

namespace skg {
// Registers every node type SkinGraph ships. Called once by each program;
// explicit (no static registration) so link order never drops a node.
void registerBuiltinNodes(NodeRegistry& registry);
}  // namespace skg
