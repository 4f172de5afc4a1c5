#pragma once
#include "graph_runtime/NodeType.h"

namespace skg {
// PhotoSet: photographs of a mold under known lights, from disk.
NodeTypeInfo makePhotoSetNode();
}  // namespace skg
