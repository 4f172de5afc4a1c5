#pragma once
#include "graph_runtime/NodeType.h"

namespace skg {
// CurveSpline: per-region normal maps joined along random curves by a multiresolution spline.
NodeTypeInfo makeCurveSplineNode();
}  // namespace skg
