#pragma once
// Where a mesh's UV layout is cut: the edges whose two triangles reach the
// same surface points through different vertices (split for different UVs).
// Vertices are matched by position, as the atlas splits them (UvAtlas.h).

#include <vector>

#include <glm/glm.hpp>

#include "graph_runtime/values/MeshValue.h"

namespace skg {

struct SeamEdge {
  glm::vec3 a, b;          // end points
  glm::vec3 normal;        // the mean of the end points' normals
  std::size_t left = 0, right = 0;  // the triangles on either side
};

std::vector<SeamEdge> uvSeamEdges(const MeshData& mesh);

}  // namespace skg
