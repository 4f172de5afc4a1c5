#pragma once
// glTF 2.0 files other tools load as SkinGraph shows them (docs/interop.md):
// a .glb with its images embedded, or a .gltf beside its .bin and PNGs.
//
// - Vertices carry MikkTSpace tangents (MikkTSpace.h), the mesh split where a
//   vertex's corners got different ones (mirror seams): TANGENT.xyz along +u,
//   w = +-1 with bitangent = w * cross(N, T) toward +v of the v-up UVs ("green
//   up" in the image), as glTF, Blender, three.js and the Khronos viewer read it.
// - TEXCOORD_0 is flipped to glTF's top-left origin (v' = 1 - v); images are
//   written as they are in memory (row 0 at the top = v' = 0).
// - The material is pbrMetallicRoughness, metallic 0: the albedo as an sRGB
//   base colour texture, the tangent-space normal map as normalTexture
//   ((n + 1) / 2, 16-bit PNG unless 8 is asked for), the roughness and
//   KHR_materials_specular factor fitted to the Lafortune lobes
//   (GltfSpecularFit.h).
// Every file goes through an AtomicFile; for .gltf the .bin and images are
// written first, so a reader never sees a .gltf whose files are missing.

#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "graph_runtime/values/MeshValue.h"

namespace skg {

struct GltfMaterialSpec {
  std::string name = "skin";
  cv::Mat baseColor;  // linear RGB(A) float32, row 0 at the top; empty: a white factor only
  cv::Mat normal;     // MikkTSpace tangent-space unit normals (CV_32FC3); empty: none
  int normalBits = 16;  // 8 or 16
  float roughness = 0.5f;
  float specularFactor = 1.0f;  // written as KHR_materials_specular when below 1
};

// The material's images as PNG bytes, as every SaveMesh format stores them:
// the base colour as 8-bit sRGB RGB (alpha dropped), the tangent-space map as
// (n + 1) / 2 in OpenGL Y at `bits` (8 or 16) per channel.
std::vector<unsigned char> baseColorPng(const cv::Mat& albedo);
std::vector<unsigned char> normalMapPng(const cv::Mat& normals, int bits);
// Writes "<stem><suffix>.png" into `folder` (beside a .gltf or an .obj),
// appends it to `written` and returns its name.
std::string writeMaterialPng(const std::filesystem::path& folder, const std::string& stem, const std::string& suffix,
                             const std::vector<unsigned char>& png, std::vector<std::filesystem::path>& written);

// Writes `path` (.glb or .gltf, by extension) and, for .gltf, its
// "<stem>.bin", "<stem>_basecolor.png" and "<stem>_normal.png". Returns every
// file written. Throws std::runtime_error naming the file.
std::vector<std::filesystem::path> writeGltf(const std::filesystem::path& path, const MeshData& mesh, const GltfMaterialSpec& material);

}  // namespace skg
