#include "MeshValue.h"

#include <stdexcept>

#include "../BinaryIO.h"

namespace skg {

MeshBounds meshBounds(const std::vector<glm::vec3>& positions) {
  MeshBounds b;
  for (const glm::vec3& p : positions) {
    b.min = glm::min(b.min, p);
    b.max = glm::max(b.max, p);
  }
  return b;
}

MeshValue::MeshValue(MeshData mesh) : mesh_(std::move(mesh)) {
  const std::size_t n = mesh_.positions.size();
  if (mesh_.normals.size() != n || mesh_.uvs.size() != n)
    throw std::invalid_argument("a Mesh needs as many normals and UVs as positions");
  for (const glm::uvec3& t : mesh_.triangles)
    if (t.x >= n || t.y >= n || t.z >= n) throw std::invalid_argument("a Mesh triangle indexes a missing vertex");
}

std::size_t MeshValue::bytes() const {
  return mesh_.positions.size() * (2 * sizeof(glm::vec3) + sizeof(glm::vec2)) + mesh_.triangles.size() * sizeof(glm::uvec3);
}

void MeshValue::write(BinaryWriter& out) const {
  out.pod(mesh_.positions);
  out.pod(mesh_.normals);
  out.pod(mesh_.uvs);
  out.pod(mesh_.triangles);
}

ValuePtr MeshValue::read(BinaryReader& in) {
  MeshData m;
  m.positions = in.pod<glm::vec3>();
  m.normals = in.pod<glm::vec3>();
  m.uvs = in.pod<glm::vec2>();
  m.triangles = in.pod<glm::uvec3>();
  return std::make_shared<MeshValue>(std::move(m));
}

}  // namespace skg
