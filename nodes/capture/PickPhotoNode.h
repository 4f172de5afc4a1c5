#pragma once
#include "graph_runtime/NodeType.h"

namespace skg {
// PickPhoto: one photograph of a PhotoSet as an Image (for viewers, figures and checks).
NodeTypeInfo makePickPhotoNode();
}  // namespace skg
