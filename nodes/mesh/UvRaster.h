#pragma once
// Which surface point each texel of a mesh's UV layout shows: the triangles
// rasterised in UV at texel centres (v up: row 0 at v = 1), each covered
// texel holding the interpolated position; the inverse of the layout, for
// textures painted from the surface (the default head's albedo) and for
// checks of what the layout covers.

#include <opencv2/core.hpp>

#include "graph_runtime/values/MeshValue.h"

namespace skg {

// CV_32FC4: (x, y, z, 1) on covered texels, (0, 0, 0, 0) elsewhere. A texel on
// an edge shared by two triangles goes to the later one (both give the same point).
cv::Mat rasterizeSurfacePositions(const MeshData& mesh, cv::Size size);

}  // namespace skg
