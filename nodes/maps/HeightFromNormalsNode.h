#pragma once
#include "graph_runtime/NodeType.h"

namespace skg {
// HeightFromNormals: height, displacement and cavity maps from a normal map.
NodeTypeInfo makeHeightFromNormalsNode();
}  // namespace skg
