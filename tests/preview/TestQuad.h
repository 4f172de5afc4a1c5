#pragma once
// The renderer tests' simplest mesh: a unit quad in the z = 0 plane facing
// +z, UVs (x, y) + 0.5, so a pixel's shading is known in closed form; and
// skin without its lobes, to see the diffuse alone.
#include "graph_runtime/values/MeshValue.h"
#include "preview/Lafortune.h"

namespace skg::test {

inline MeshData unitQuad() {
  MeshData m;
  for (auto [x, y] : {std::pair{-0.5f, -0.5f}, {0.5f, -0.5f}, {0.5f, 0.5f}, {-0.5f, 0.5f}}) {
    m.positions.emplace_back(x, y, 0);
    m.normals.emplace_back(0, 0, 1);
    m.uvs.emplace_back(x + 0.5f, y + 0.5f);
  }
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

inline LafortuneBrdf noLobes() {
  LafortuneBrdf b = LafortuneBrdf::measuredSkin();
  for (auto& l : b.lobes) l.cxy = l.cz = glm::vec3(0), l.n = glm::vec3(1);
  return b;
}

}  // namespace skg::test
