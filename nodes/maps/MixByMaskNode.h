#pragma once
#include "graph_runtime/NodeType.h"

namespace skg {
// MixByMask (ImageOps.h).
NodeTypeInfo makeMixByMaskNode();
}  // namespace skg
