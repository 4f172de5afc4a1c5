#include "GltfWriter.h"

#include <cstdint>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "common/Vectors.h"
#include "graph_runtime/AtomicFile.h"
#include "io/ImageFile.h"
#include "io/NormalEncoding.h"
#include "mesh/MikkTSpace.h"

namespace skg {
namespace {

using nlohmann::json;

constexpr int kFloat = 5126, kUint = 5125, kArrayBuffer = 34962, kElementBuffer = 34963;
constexpr int kLinear = 9729, kLinearMipmapLinear = 9987, kClampToEdge = 33071;

// The document and its binary chunk, before they are laid out as files.
class GltfBuilder {
public:
  std::size_t append(const void* data, std::size_t size) {
    while (bin_.size() % 4) bin_.push_back(0);
    const std::size_t offset = bin_.size();
    bin_.insert(bin_.end(), static_cast<const unsigned char*>(data), static_cast<const unsigned char*>(data) + size);
    return offset;
  }
  std::size_t view(const void* data, std::size_t bytes, int target) {
    json v = {{"buffer", 0}, {"byteOffset", append(data, bytes)}, {"byteLength", bytes}};
    if (target) v["target"] = target;
    views_.push_back(v);
    return views_.size() - 1;
  }
  std::size_t accessor(const void* data, std::size_t bytes, const char* type, int componentType, std::size_t count, int target,
                       const json& extra = json::object()) {
    json a = {{"bufferView", view(data, bytes, target)}, {"componentType", componentType}, {"count", count}, {"type", type}};
    a.update(extra);
    accessors_.push_back(a);
    return accessors_.size() - 1;
  }
  json& views() { return views_; }
  json& accessors() { return accessors_; }
  std::vector<unsigned char>& bin() { return bin_; }

private:
  std::vector<unsigned char> bin_;
  json views_ = json::array(), accessors_ = json::array();
};

}  // namespace

std::vector<unsigned char> baseColorPng(const cv::Mat& albedo) {
  cv::Mat rgb;
  if (albedo.channels() == 4) cv::cvtColor(albedo, rgb, cv::COLOR_RGBA2RGB);
  else if (albedo.channels() == 3) rgb = albedo;
  else throw std::runtime_error("the base colour must be RGB or RGBA");
  ImageWriteOptions o;
  o.bitDepth = BitDepth::U8;
  o.colorSpace = ColorSpace::SRGB;
  return encodeImage("basecolor.png", rgb, o);
}

std::vector<unsigned char> normalMapPng(const cv::Mat& normals, int bits) {
  ImageWriteOptions o;
  o.bitDepth = bits == 8 ? BitDepth::U8 : BitDepth::U16;
  o.isData = true;
  return encodeImage("normal.png", encodeNormals(normals, NormalConvention::OpenGL), o);
}

std::string writeMaterialPng(const std::filesystem::path& folder, const std::string& stem, const std::string& suffix,
                             const std::vector<unsigned char>& png, std::vector<std::filesystem::path>& written) {
  const std::string name = stem + suffix + ".png";
  writeFileAtomically(folder / name, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()), {FileKind::Png});
  written.push_back(folder / name);
  return name;
}

std::vector<std::filesystem::path> writeGltf(const std::filesystem::path& path, const MeshData& source, const GltfMaterialSpec& material) {
  const std::string ext = lowerExtension(path);
  if (ext != ".glb" && ext != ".gltf") throw std::runtime_error(path.string() + ": glTF files end in .glb or .gltf");
  const bool binary = ext == ".glb";
  if (source.triangles.empty()) throw std::runtime_error(path.string() + ": the mesh has no triangles");

  const TangentMesh tm = withMikkTSpaceTangents(source);
  const MeshData& m = tm.mesh;
  GltfBuilder b;
  const std::size_t n = m.positions.size();
  std::vector<glm::vec3> normals(m.normals);
  for (auto& v : normals) v = safeNormalize(v, glm::vec3(0, 0, 1));
  const MeshBounds box = meshBounds(m.positions);
  json attributes;
  attributes["POSITION"] = b.accessor(m.positions.data(), n * sizeof(glm::vec3), "VEC3", kFloat, n, kArrayBuffer,
                                      {{"min", {box.min.x, box.min.y, box.min.z}}, {"max", {box.max.x, box.max.y, box.max.z}}});
  attributes["NORMAL"] = b.accessor(normals.data(), n * sizeof(glm::vec3), "VEC3", kFloat, n, kArrayBuffer);
  attributes["TANGENT"] = b.accessor(tm.tangents.data(), n * sizeof(glm::vec4), "VEC4", kFloat, n, kArrayBuffer);
  std::vector<glm::vec2> uv(m.uvs);
  for (auto& t : uv) t.y = 1.0f - t.y;  // glTF's UV origin is top-left
  attributes["TEXCOORD_0"] = b.accessor(uv.data(), n * sizeof(glm::vec2), "VEC2", kFloat, n, kArrayBuffer);
  const std::size_t indices =
      b.accessor(m.triangles.data(), m.triangles.size() * sizeof(glm::uvec3), "SCALAR", kUint, m.triangles.size() * 3, kElementBuffer);

  // Images: embedded buffer views in a .glb, files beside a .gltf.
  const std::string stem = path.stem().string();
  const std::filesystem::path folder = path.parent_path();
  std::vector<std::filesystem::path> written;
  json images = json::array(), textures = json::array();
  auto addImage = [&](const std::vector<unsigned char>& png, const std::string& suffix) {
    if (binary) {
      images.push_back({{"bufferView", b.view(png.data(), png.size(), 0)}, {"mimeType", "image/png"}});
    } else {
      images.push_back({{"uri", writeMaterialPng(folder, stem, suffix, png, written)}});
    }
    textures.push_back({{"sampler", 0}, {"source", images.size() - 1}});
    return textures.size() - 1;
  };
  json pbr = {{"metallicFactor", 0.0}, {"roughnessFactor", material.roughness}};
  json mat = {{"name", material.name}};
  if (!material.baseColor.empty()) pbr["baseColorTexture"] = {{"index", addImage(baseColorPng(material.baseColor), "_basecolor")}};
  if (!material.normal.empty()) mat["normalTexture"] = {{"index", addImage(normalMapPng(material.normal, material.normalBits), "_normal")}};
  mat["pbrMetallicRoughness"] = pbr;
  json doc = {{"asset", {{"version", "2.0"}, {"generator", "SkinGraph"}}},
              {"scene", 0},
              {"scenes", {{{"nodes", {0}}}}},
              {"nodes", {{{"mesh", 0}, {"name", stem}}}},
              {"meshes", {{{"name", stem}, {"primitives", {{{"attributes", attributes}, {"indices", indices}, {"material", 0}, {"mode", 4}}}}}}},
              {"materials", {mat}},
              {"accessors", b.accessors()},
              {"bufferViews", b.views()}};
  if (material.specularFactor < 1.0f) {
    doc["materials"][0]["extensions"] = {{"KHR_materials_specular", {{"specularFactor", material.specularFactor}}}};
    doc["extensionsUsed"] = {"KHR_materials_specular"};
  }
  if (!textures.empty()) {
    doc["images"] = images;
    doc["textures"] = textures;
    doc["samplers"] = {{{"magFilter", kLinear}, {"minFilter", kLinearMipmapLinear}, {"wrapS", kClampToEdge}, {"wrapT", kClampToEdge}}};
  }
  std::vector<unsigned char>& bin = b.bin();
  while (bin.size() % 4) bin.push_back(0);

  if (!binary) {
    const std::string binName = stem + ".bin";
    writeFileAtomically(folder / binName, std::string_view(reinterpret_cast<const char*>(bin.data()), bin.size()), {FileKind::Any});
    written.push_back(folder / binName);
    doc["buffers"] = {{{"byteLength", bin.size()}, {"uri", binName}}};
    const std::string text = doc.dump(1);
    writeFileAtomically(path, text, {FileKind::Json});
    written.push_back(path);
    return written;
  }
  doc["buffers"] = {{{"byteLength", bin.size()}}};
  std::string text = doc.dump();
  while (text.size() % 4) text.push_back(' ');
  const std::uint64_t total = 12 + 8 + text.size() + 8 + bin.size();
  if (total > 0xFFFFFFFFull) throw std::runtime_error(path.string() + ": over 4 GiB, more than a .glb can hold; write .gltf");
  AtomicFile file(path, {FileKind::Glb});
  auto u32 = [&file](std::uint32_t v) { file.write(std::string_view(reinterpret_cast<const char*>(&v), 4)); };
  u32(0x46546C67);  // "glTF"
  u32(2);
  u32(static_cast<std::uint32_t>(total));
  u32(static_cast<std::uint32_t>(text.size()));
  u32(0x4E4F534A);  // "JSON"
  file.write(text);
  u32(static_cast<std::uint32_t>(bin.size()));
  u32(0x004E4942);  // "BIN\0"
  file.write(std::string_view(reinterpret_cast<const char*>(bin.data()), bin.size()));
  file.commit();
  written.push_back(path);
  return written;
}

}  // namespace skg
