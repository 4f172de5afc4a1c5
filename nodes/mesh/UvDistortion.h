#pragma once
// How a mesh's UV layout stretches texels: per triangle, the Jacobian of the
// map from texel coordinates to the surface (the 3x2 matrix [dP/dx dP/dy] of
// the affine map over the triangle, x = u * width, y = v * height: on a 2:1
// map a UV square is two texels by one), its singular values s1 >= s2, the anisotropy
// s1 / s2 (1: texels stay square; 2: a texel covers a 2:1 rectangle) and the
// texel density of a map of a given size (texels per cm^2 of surface). And
// area-weighted summaries over a chosen set of triangles: "95 % of the face
// island's area has anisotropy <= 1.5" is the 95th percentile, weighted by
// surface area, of the face's triangles. The measure behind issue #18's UV
// checks (docs/heads.md).

#include <functional>
#include <vector>

#include <opencv2/core.hpp>

#include "graph_runtime/values/MeshValue.h"

namespace skg {

struct TriangleDistortion {
  double anisotropy = 1.0;   // s1 / s2; infinity for a triangle collapsed in UV or on the surface
  double texelsPerCm2 = 0.0;  // of the map's size, over this triangle
  double surfaceCm2 = 0.0;    // the triangle's area on the surface
  double uvArea = 0.0;        // its area in UV (the unit square is 1)
};

// unitMetres: mesh units in metres (the heads are in metres: 1).
std::vector<TriangleDistortion> uvDistortion(const MeshData& mesh, cv::Size map, double unitMetres = 1.0);

struct DistortionSummary {
  double surfaceCm2 = 0.0, uvArea = 0.0;
  double anisotropyP50 = 1.0, anisotropyP95 = 1.0;  // area-weighted percentiles
  double densityP10 = 0.0, densityP50 = 0.0, densityP90 = 0.0;
  int triangles = 0;
};

// Over the triangles `include` accepts (all when empty), weighted by surface area.
DistortionSummary summarizeDistortion(const std::vector<TriangleDistortion>& triangles, const std::function<bool(std::size_t)>& include = {});

}  // namespace skg
