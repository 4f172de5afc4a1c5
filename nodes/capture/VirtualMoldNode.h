#pragma once
#include "graph_runtime/NodeType.h"

namespace skg {
// VirtualMold: a procedural skin mold photographed on the turntable, with ground truth.
NodeTypeInfo makeVirtualMoldNode();
}  // namespace skg
