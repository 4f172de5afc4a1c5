#include "UvSeams.h"

#include <map>

#include "MeshTopology.h"

namespace skg {

std::vector<SeamEdge> uvSeamEdges(const MeshData& m) {
  const std::vector<unsigned> id = weldedVertexIds(m.positions);  // split copies share one
  // Per welded edge, the triangles on it and the vertex pair each uses.
  struct Use {
    std::size_t triangle;
    unsigned a, b;
  };
  std::map<std::pair<unsigned, unsigned>, std::vector<Use>> edges;
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      unsigned a = m.triangles[t][k], b = m.triangles[t][(k + 1) % 3];
      if (id[a] > id[b]) std::swap(a, b);
      edges[{id[a], id[b]}].push_back({t, a, b});
    }
  std::vector<SeamEdge> out;
  for (const auto& [key, uses] : edges) {
    if (uses.size() != 2 || (uses[0].a == uses[1].a && uses[0].b == uses[1].b)) continue;
    SeamEdge e;
    e.a = m.positions[uses[0].a], e.b = m.positions[uses[0].b];
    e.normal = glm::normalize(m.normals[uses[0].a] + m.normals[uses[0].b]);
    e.left = uses[0].triangle, e.right = uses[1].triangle;
    out.push_back(e);
  }
  return out;
}

}  // namespace skg
