#include "TangentBakeNode.h"

#include "TangentBake.h"
#include "graph_runtime/ComputeContext.h"

namespace skg {

NodeTypeInfo makeTangentBakeNode() {
  NodeTypeInfo t;
  t.name = "TangentBake";
  t.category = "Mesh";
  t.doc = "Per-vertex texture-space frames dU, dV, N_uv: the paper's plane-gradient basis or the standard glTF basis.";
  t.inputs = {{"mesh", {ValueType::Mesh}, true, false, "a mesh with UVs"}};
  t.outputs = {
      {"frames", ValueType::TangentFrames, "per vertex dU, dV, N_uv and handedness"},
      {"mesh", ValueType::Mesh, "the mesh, passed through"},
  };
  t.params = {ParamSpec::choice("basis", "paper", {"paper", "standard"},
                                "paper: equations 2-6 (dU = dP/du, dV = dP/dv, normalised); standard: orthonormal "
                                "tangent frame with handedness, as glTF and common bakers use")};
  t.kernel = std::make_shared<FunctionKernel>([](ComputeContext& ctx) {
    const auto mesh = ctx.input<MeshValue>("mesh");
    TangentFramesData f = ctx.params().getString("basis") == "standard" ? bakeStandardFrames(mesh->mesh()) : bakePaperFrames(mesh->mesh());
    ctx.setOutput("frames", std::make_shared<TangentFramesValue>(std::move(f)));
    ctx.setOutput("mesh", mesh);
  });
  return t;
}

}  // namespace skg
