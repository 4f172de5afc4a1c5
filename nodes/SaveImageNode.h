#pragma once
#include "graph_runtime/NodeType.h"

namespace skg {
// SaveImage (sink): writes an Image, NormalMap or LabelMap to a file.
NodeTypeInfo makeSaveImageNode();
}  // namespace skg
