#include "ObjWriter.h"

#include <cstdio>
#include <stdexcept>
#include <string>

#include "graph_runtime/AtomicFile.h"

namespace skg {
namespace {

// Shortest round-tripping float text, locale-independent.
void appendFloat(std::string& out, float v) {
  char buf[32];
  const int n = std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(v));
  out.append(buf, static_cast<std::size_t>(n));
}

}  // namespace

std::vector<std::filesystem::path> writeObj(const std::filesystem::path& path, const MeshData& m, const GltfMaterialSpec& material) {
  if (lowerExtension(path) != ".obj") throw std::runtime_error(path.string() + ": OBJ files end in .obj");
  if (m.triangles.empty()) throw std::runtime_error(path.string() + ": the mesh has no triangles");
  const std::string stem = path.stem().string();
  const std::filesystem::path folder = path.parent_path();
  std::vector<std::filesystem::path> written;

  std::string mtl = "# SkinGraph material (docs/interop.md)\nnewmtl " + material.name + "\n";
  mtl += "Kd 1 1 1\nKs 0.04 0.04 0.04\nPm 0\nPr ";
  appendFloat(mtl, material.roughness);
  mtl += "\n";
  if (!material.baseColor.empty()) mtl += "map_Kd " + writeMaterialPng(folder, stem, "_basecolor", baseColorPng(material.baseColor), written) + "\n";
  if (!material.normal.empty()) {
    const std::string name = writeMaterialPng(folder, stem, "_normal", normalMapPng(material.normal, material.normalBits), written);
    // `norm` (the PBR extension) and `map_Bump -bm 1` (what Blender's importer reads as a normal map).
    mtl += "norm " + name + "\nmap_Bump -bm 1 " + name + "\n";
  }
  writeFileAtomically(folder / (stem + ".mtl"), mtl, {FileKind::Text});
  written.push_back(folder / (stem + ".mtl"));

  std::string obj = "# SkinGraph\nmtllib " + stem + ".mtl\no " + stem + "\n";
  obj.reserve(m.positions.size() * 96 + m.triangles.size() * 40);
  for (const glm::vec3& p : m.positions) {
    obj += "v ";
    appendFloat(obj, p.x), obj += ' ', appendFloat(obj, p.y), obj += ' ', appendFloat(obj, p.z), obj += '\n';
  }
  for (const glm::vec2& t : m.uvs) {
    obj += "vt ";
    appendFloat(obj, t.x), obj += ' ', appendFloat(obj, t.y), obj += '\n';
  }
  for (const glm::vec3& n : m.normals) {
    obj += "vn ";
    appendFloat(obj, n.x), obj += ' ', appendFloat(obj, n.y), obj += ' ', appendFloat(obj, n.z), obj += '\n';
  }
  obj += "usemtl " + material.name + "\ns 1\n";
  for (const glm::uvec3& t : m.triangles) {
    obj += 'f';
    for (int k = 0; k < 3; ++k) {
      const std::string i = std::to_string(t[k] + 1);
      obj += ' ' + i + '/' + i + '/' + i;
    }
    obj += '\n';
  }
  writeFileAtomically(path, obj, {FileKind::Text});
  written.push_back(path);
  return written;
}

}  // namespace skg
