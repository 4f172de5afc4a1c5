#pragma once
#include "graph_runtime/NodeType.h"

namespace skg {
// Synthesize: grows a captured normal map (the exemplar) into as much skin as a region needs.
NodeTypeInfo makeSynthesizeNode();
}  // namespace skg
