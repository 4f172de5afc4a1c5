#pragma once
#include "graph_runtime/NodeType.h"

namespace skg {
// ChannelPack (ImageOps.h).
NodeTypeInfo makeChannelPackNode();
}  // namespace skg
