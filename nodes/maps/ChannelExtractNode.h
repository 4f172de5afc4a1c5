#pragma once
#include "graph_runtime/NodeType.h"

namespace skg {
// ChannelExtract (ImageOps.h).
NodeTypeInfo makeChannelExtractNode();
}  // namespace skg
