#include "TangentSpaceBakeNode.h"

#include "TangentSpaceBake.h"
#include "graph_runtime/ComputeContext.h"
#include "graph_runtime/CostLimits.h"
#include "graph_runtime/values/NormalMapValue.h"

namespace skg {

NodeTypeInfo makeTangentSpaceBakeNode() {
  NodeTypeInfo t;
  t.name = "TangentSpaceBake";
  t.category = "Export";
  t.doc = "Re-expresses a texture-space detail map as the mesh's MikkTSpace tangent-space normal map (Blender, Unreal, Unity, "
          "Marmoset, glTF), with edge padding; shaded with TangentBake's mikktspace basis it looks as the paper basis shows "
          "the detail map.";
  t.inputs = {
      {"mesh", {ValueType::Mesh}, true, false, "the mesh whose UV atlas the map is for"},
      {"frames", {ValueType::TangentFrames}, true, false, "the paper (or standard) frames the detail map is shaded with"},
      {"normals", {ValueType::NormalMap}, true, false, "the texture-space detail map (a grown or assembled face map)"},
  };
  t.outputs = {{"normals", ValueType::NormalMap, "MikkTSpace tangent-space normals; mask = texels the triangles cover"}};
  t.params = {
      ParamSpec::integer("width", 0, 0, 65536, "output width in texels (0: the detail map's)").asResolution(),
      ParamSpec::integer("height", 0, 0, 65536, "output height in texels (0: the detail map's)").asResolution(),
      ParamSpec::integer("padding", 16, 0, 256, "texels of edge padding grown around each UV island (8 or more for mipmaps)"),
  };
  t.kernel = std::make_shared<FunctionKernel>([](ComputeContext& ctx) {
    const auto mesh = ctx.input<MeshValue>("mesh");
    const auto frames = ctx.input<TangentFramesValue>("frames");
    const auto detail = ctx.input<NormalMapValue>("normals");
    if (detail->space() != NormalSpace::Texture)
      throw std::runtime_error(std::string("input 'normals' is already a ") + normalSpaceName(detail->space()) +
                               " map; TangentSpaceBake converts texture-space maps");
    if (frames->frames().basis == "mikktspace")
      throw std::runtime_error("input 'frames' is MikkTSpace; connect the paper (or standard) frames the detail map is shaded with");
    if (frames->frames().dU.size() != mesh->mesh().positions.size())
      throw std::runtime_error("input 'frames' has " + std::to_string(frames->frames().dU.size()) + " vertices, the mesh " +
                               std::to_string(mesh->mesh().positions.size()) + ": bake the frames from this mesh");
    const ParamSet& p = ctx.params();
    TangentSpaceBakeOptions o;
    o.width = static_cast<int>(p.getInt("width"));
    o.height = static_cast<int>(p.getInt("height"));
    o.padding = static_cast<int>(p.getInt("padding"));
    const double w = o.width ? o.width : detail->normals().cols, h = o.height ? o.height : detail->normals().rows;
    // The map, its coverage and one coverage copy for the padding.
    ctx.checkCost({w * h * o.padding * 4e-9, w * h * 14.0, "TangentSpaceBake at " + sizeText(w, h), "lower width and height"});
    TangentSpaceBakeResult r = bakeTangentSpaceNormals(withMikkTSpaceTangents(mesh->mesh()), frames->frames(), detail->normals(), o);
    cv::Mat islands = r.coverage == 255;
    ctx.setOutput("normals", std::make_shared<NormalMapValue>(std::move(r.normals), std::move(islands), NormalSpace::Tangent));
  });
  return t;
}

}  // namespace skg
