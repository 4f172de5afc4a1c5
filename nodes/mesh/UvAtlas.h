#pragma once
// A UV atlas for a closed mesh from charts the caller chooses: the mesh is cut
// into islands (where neighbouring triangles belong to different charts, or
// where the caller marks an edge as a seam), each island is flattened by a
// least-squares conformal map (ConformalMap.h), turned so that its guess's
// "up" is +v, scaled to its chart's texel density and packed into the map by
// a bottom-left skyline (the first chart's islands first and upright, the
// rest by decreasing area, each turned a quarter where that places it lower),
// all at one common scale found by bisection so that the whole atlas fits
// with `gap` texels between islands.
//
// Vertices on a seam are split (one per island), positions and normals
// unchanged, so the seams do not show in shading.

#include <functional>
#include <vector>

#include <glm/glm.hpp>
#include <opencv2/core.hpp>

#include "graph_runtime/values/MeshValue.h"

namespace skg {

struct AtlasChart {
  double density = 1.0;  // texels per area relative to chart 0's (1: as dense)
  // A rough flattening of a point of this chart with +y up (a projection):
  // seeds the solve and gives the island's orientation.
  std::function<glm::dvec2(const glm::dvec3&)> guess;
  // Where to pin the conformal map (the island's vertices nearest these two
  // points); none: its two vertices furthest apart.
  std::vector<glm::dvec3> pins;
};

struct AtlasOptions {
  cv::Size map{4096, 2048};  // texels: UV (1, 1) is (width, height)
  int gap = 24;              // texels between islands and from the map's edges
  // The conformal maps' tolerance (ConformalMap.h). From the charts' guesses
  // and the multilevel start, 1e-4 leaves the default head's texel densities
  // within 3 % of a solve to 1e-7 at a fifth of the cost.
  double conformalTolerance = 1e-4;
};

struct AtlasResult {
  MeshData mesh;                       // split at the seams, with UVs (v up)
  std::vector<int> triangleChart;      // per triangle
  std::vector<int> triangleIsland;     // per triangle
  std::vector<unsigned> sourceVertex;  // per output vertex: its vertex in the input
  double texelsPerMetre = 0.0;         // chart 0's linear density
  int islands = 0, conformalIterations = 0;
};

// chartOf[t] in [0, charts.size()); seam(a, b) for two triangles sharing an
// edge inside one chart: true to cut there (may be empty). Throws
// std::invalid_argument when the islands cannot fit the map.
AtlasResult buildUvAtlas(const MeshData& mesh, const std::vector<int>& chartOf, const std::vector<AtlasChart>& charts,
                         const std::function<bool(std::size_t, std::size_t)>& seam, const AtlasOptions& options = {});

}  // namespace skg
