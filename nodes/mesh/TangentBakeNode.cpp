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
      {"mesh", ValueType::Mesh, "the mesh the frames belong to: the input, or with mirror-seam vertices split (mikktspace)"},
  };
  t.params = {ParamSpec::choice("basis", "paper", {"paper", "standard", "mikktspace"},
                                "paper: equations 2-6 (dU = dP/du, dV = dP/dv, normalised), for texture-space maps; standard: "
                                "orthonormal per-vertex tangent frame with handedness; mikktspace: MikkTSpace, for tangent-space "
                                "maps (Blender, Unreal, Unity, glTF), with mirror-seam vertices split in the mesh output")};
  t.kernel = std::make_shared<FunctionKernel>([](ComputeContext& ctx) {
    const auto mesh = ctx.input<MeshValue>("mesh");
    const std::string basis = ctx.params().getString("basis");
    if (basis == "mikktspace") {
      MeshData split;
      TangentFramesData f = bakeMikkTSpaceFrames(mesh->mesh(), split);
      ctx.setOutput("frames", std::make_shared<TangentFramesValue>(std::move(f)));
      ctx.setOutput("mesh", std::make_shared<MeshValue>(std::move(split)));
      return;
    }
    TangentFramesData f = basis == "standard" ? bakeStandardFrames(mesh->mesh()) : bakePaperFrames(mesh->mesh());
    ctx.setOutput("frames", std::make_shared<TangentFramesValue>(std::move(f)));
    ctx.setOutput("mesh", mesh);
  });
  return t;
}

}  // namespace skg
