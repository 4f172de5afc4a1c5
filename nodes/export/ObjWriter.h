#pragma once
// Wavefront OBJ + MTL for tools that want them: positions, v-up UVs (OBJ's own
// origin), normals, triangles, and a material with the base colour, the
// tangent-space normal map and the PBR extension's roughness (Pr) and
// metallic (Pm). OBJ carries no tangents: importers compute MikkTSpace on
// these vertices (Blender does), which is what the normal map was baked for.

#include <filesystem>
#include <vector>

#include "GltfWriter.h"

namespace skg {

// Writes `path` (.obj), "<stem>.mtl" and the material's PNGs (as writeGltf's
// .gltf does). Returns every file written.
std::vector<std::filesystem::path> writeObj(const std::filesystem::path& path, const MeshData& mesh, const GltfMaterialSpec& material);

}  // namespace skg
