#pragma once
#include "graph_runtime/NodeType.h"

namespace skg {
// TextureStats (sink): measures a grown map against its exemplar; the numbers go to the cook report.
NodeTypeInfo makeTextureStatsNode();
}  // namespace skg
