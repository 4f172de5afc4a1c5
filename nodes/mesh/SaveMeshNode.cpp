#include "SaveMeshNode.h"

#include "export/GltfSpecularFit.h"
#include "export/GltfWriter.h"
#include "export/ObjWriter.h"
#include "graph_runtime/AtomicFile.h"
#include "graph_runtime/ComputeContext.h"
#include "graph_runtime/values/ImageValue.h"
#include "graph_runtime/values/NormalMapValue.h"

namespace skg {
namespace {

// The measured skin lobes' glTF fit (GltfSpecularFit.h), made once a process.
const GltfSpecularFit& measuredSkinFit() {
  static const GltfSpecularFit fit = fitGltfSpecular(LafortuneBrdf::measuredSkin());
  return fit;
}

}  // namespace

NodeTypeInfo makeSaveMeshNode() {
  NodeTypeInfo t;
  t.name = "SaveMesh";
  t.version = 2;  // 2: MikkTSpace tangents always, a material, .gltf and .obj; the frames input is retired
  t.category = "Output";
  t.doc = "Writes the mesh with its material for other tools: glTF 2.0 (.glb with embedded maps, or .gltf + .bin + PNGs) with "
          "MikkTSpace tangents, or OBJ + MTL + PNGs (docs/interop.md). Earlier versions took 'frames'; the tangents are now "
          "always MikkTSpace, computed from the mesh, so links into 'frames' are dropped.";
  t.sink = true;
  t.inputs = {
      {"mesh", {ValueType::Mesh}, true, false, "the mesh"},
      {"albedo", {ValueType::Image}, false, false, "optional base colour, linear RGB(A) (written as an sRGB PNG)"},
      {"normals", {ValueType::NormalMap}, false, false, "optional MikkTSpace tangent-space normal map (TangentSpaceBake)"},
  };
  t.retiredInputs = {"frames"};
  t.params = {
      ParamSpec::file("path", "mesh.glb", FileRole::Write, "the .glb, .gltf or .obj to write; relative to --output-dir when given",
                      "glTF binary (*.glb);;glTF (*.gltf);;Wavefront OBJ (*.obj)"),
      ParamSpec::choice("normal_bits", "16", {"16", "8"}, "bits per channel of the normal-map PNG (16 unless a tool needs 8)"),
      ParamSpec::choice("specular", "fit_lafortune", {"fit_lafortune", "manual"},
                        "fit_lafortune: roughness and specular fitted to the measured skin lobes; manual: the values below"),
      ParamSpec::real("roughness", 0.6, 0.0, 1.0, "glTF roughness when specular = manual"),
      ParamSpec::real("specular_factor", 1.0, 0.0, 1.0, "KHR_materials_specular factor when specular = manual"),
  };
  t.upgradeParams = [](nlohmann::json&, int) {};  // v1's only parameter, path, is unchanged
  t.kernel = std::make_shared<FunctionKernel>([](ComputeContext& ctx) {
    const ParamSet& p = ctx.params();
    const auto mesh = ctx.input<MeshValue>("mesh");
    const auto albedo = ctx.optionalInput<ImageValue>("albedo");
    const auto normals = ctx.optionalInput<NormalMapValue>("normals");
    if (normals && normals->space() != NormalSpace::Tangent)
      throw std::runtime_error(std::string("input 'normals' is a ") + normalSpaceName(normals->space()) +
                               " map; other tools read tangent-space maps: convert it with TangentSpaceBake");
    if (albedo && albedo->image().channels() < 3) throw std::runtime_error("input 'albedo' must be RGB or RGBA");
    const auto path = ctx.resolveOutputPath(p.getString("path"));
    const std::string ext = lowerExtension(path);
    if (ext != ".glb" && ext != ".gltf" && ext != ".obj")
      throw std::runtime_error(path.string() + ": SaveMesh writes .glb, .gltf or .obj; '" + ext + "' is none of them");
    GltfMaterialSpec material;
    if (albedo) material.baseColor = albedo->image();
    if (normals) material.normal = normals->normals();
    material.normalBits = p.getString("normal_bits") == "8" ? 8 : 16;
    if (p.getString("specular") == "manual") {
      material.roughness = static_cast<float>(p.getFloat("roughness"));
      material.specularFactor = static_cast<float>(p.getFloat("specular_factor"));
    } else {
      material.roughness = measuredSkinFit().roughness;
      material.specularFactor = measuredSkinFit().specularFactor;
    }
    const std::vector<std::filesystem::path> files =
        ext == ".obj" ? writeObj(path, mesh->mesh(), material) : writeGltf(path, mesh->mesh(), material);
    for (const auto& f : files) ctx.recordFileWritten(f);
  });
  return t;
}

}  // namespace skg
