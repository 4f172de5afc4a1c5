#pragma once
#include "graph_runtime/NodeType.h"

namespace skg {
// TangentSpaceBake: a texture-space detail map re-expressed as the mesh's
// MikkTSpace tangent-space normal map (TangentSpaceBake.h).
NodeTypeInfo makeTangentSpaceBakeNode();
}  // namespace skg
