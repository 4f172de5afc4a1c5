#pragma once
#include "graph_runtime/NodeType.h"

namespace skg {
// PhotometricStereo: PhotoSet -> normals, albedo, residual.
NodeTypeInfo makePhotometricStereoNode();
}  // namespace skg
