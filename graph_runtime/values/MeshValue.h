#pragma once
#include <cmath>
#include <vector>

#include <glm/glm.hpp>

#include "../Value.h"

namespace skg {

// A triangle mesh with per-vertex positions, normals and one UV set. Vertices
// on a UV seam are split (one vertex per distinct UV), as renderers need.
struct MeshData {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<glm::vec2> uvs;
  std::vector<glm::uvec3> triangles;
};

// Axis-aligned bounding box of positions (min > max when there are none).
struct MeshBounds {
  glm::vec3 min{INFINITY}, max{-INFINITY};
  glm::vec3 centre() const { return 0.5f * (min + max); }
};
MeshBounds meshBounds(const std::vector<glm::vec3>& positions);

class MeshValue final : public Value {
public:
  explicit MeshValue(MeshData mesh);  // throws std::invalid_argument on inconsistent arrays
  ValueType type() const override { return ValueType::Mesh; }
  std::size_t bytes() const override;
  void write(BinaryWriter& out) const override;
  static ValuePtr read(BinaryReader& in);

  const MeshData& mesh() const { return mesh_; }

private:
  MeshData mesh_;
};

}  // namespace skg
