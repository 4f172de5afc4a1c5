#include "DefaultHeadNode.h"

#include "DefaultHead.h"
#include "graph_runtime/ComputeContext.h"
#include "graph_runtime/values/ImageValue.h"

namespace skg {

NodeTypeInfo makeDefaultHeadNode() {
  NodeTypeInfo t;
  t.name = "DefaultHead";
  t.category = "Mesh";
  t.doc = "The embedded procedural head (about 50k vertices, sculpted in code; conformal UV islands: face, back, neck, ears) and its procedural skin-tone albedo.";
  t.version = 2;  // 2: the sculpted head and its conformal atlas (v1: a surface over directions, two islands)
  t.upgradeParams = [](nlohmann::json&, int) {};  // the parameters are unchanged
  t.outputs = {
      {"mesh", ValueType::Mesh, "positions (metres, y up, facing +z), normals, UVs (v up), triangles"},
      {"albedo", ValueType::Image, "RGBA linear skin tone in the head's UV space; alpha = texels the UV islands use"},
  };
  t.params = {
      ParamSpec::integer("albedo_width", 2048, 64, 16384, "albedo width, pixels (the height is half)").asResolution(),
      ParamSpec::integer("seed", 1, 0, 1000000000, "seed of the albedo's mottling"),
      ParamSpec::real("scale", 1.0, 0.01, 100.0, "uniform scale of the mesh (1 = metres)"),
  };
  t.kernel = std::make_shared<FunctionKernel>([](ComputeContext& ctx) {
    const ParamSet& p = ctx.params();
    HeadOptions o;
    o.scale = static_cast<float>(p.getFloat("scale"));
    ctx.setOutput("mesh", std::make_shared<MeshValue>(makeDefaultHead(o)));
    ctx.checkCancelled();
    const int w = static_cast<int>(p.getInt("albedo_width"));
    ctx.checkCost({0.0, double(w) * double(std::max(1, w / 2)) * 16.0 * 2.0, "DefaultHead albedo at " + sizeText(w, std::max(1, w / 2)),
                   "lower albedo_width"});
    ctx.setOutput("albedo", std::make_shared<ImageValue>(makeHeadAlbedo(w, std::max(1, w / 2), static_cast<std::uint64_t>(p.getInt("seed")))));
  });
  return t;
}

}  // namespace skg
