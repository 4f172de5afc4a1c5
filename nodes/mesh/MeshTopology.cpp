#include "MeshTopology.h"

#include <map>
#include <tuple>

namespace skg {

std::unordered_map<std::uint64_t, std::vector<std::size_t>> trianglesByEdge(const std::vector<glm::uvec3>& triangles) {
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> edges;
  for (std::size_t t = 0; t < triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) edges[edgeKey(triangles[t][k], triangles[t][(k + 1) % 3])].push_back(t);
  return edges;
}

std::vector<unsigned> weldedVertexIds(const std::vector<glm::vec3>& positions) {
  std::map<std::tuple<float, float, float>, unsigned> ids;
  std::vector<unsigned> id(positions.size());
  for (std::size_t v = 0; v < positions.size(); ++v)
    id[v] = ids.emplace(std::make_tuple(positions[v].x, positions[v].y, positions[v].z), static_cast<unsigned>(ids.size())).first->second;
  return id;
}

}  // namespace skg
