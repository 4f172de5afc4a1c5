#pragma once
#include "graph_runtime/NodeType.h"

namespace skg {
// RegionMask: named points on the albedo map -> a region label per texel.
NodeTypeInfo makeRegionMaskNode();
// RegionSelect: one region of a LabelMap as a coverage mask (grown by a margin) for Synthesize.
NodeTypeInfo makeRegionSelectNode();
}  // namespace skg
