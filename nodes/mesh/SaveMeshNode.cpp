#include "SaveMeshNode.h"

#include "MeshFile.h"
#include "graph_runtime/ComputeContext.h"

namespace skg {

NodeTypeInfo makeSaveMeshNode() {
  NodeTypeInfo t;
  t.name = "SaveMesh";
  t.category = "Output";
  t.doc = "Writes the mesh, with its frames when given, as a glTF 2.0 binary (.glb) for other tools.";
  t.sink = true;
  t.inputs = {
      {"mesh", {ValueType::Mesh}, true, false, "the mesh"},
      {"frames", {ValueType::TangentFrames}, false, false, "optional frames: written as TANGENT (and _DV)"},
  };
  t.params = {ParamSpec::file("path", "mesh.glb", FileRole::Write, "the .glb to write; relative to --output-dir when given", "glTF binary (*.glb)")};
  t.kernel = std::make_shared<FunctionKernel>([](ComputeContext& ctx) {
    const auto mesh = ctx.input<MeshValue>("mesh");
    const auto frames = ctx.optionalInput<TangentFramesValue>("frames");
    if (frames && frames->frames().dU.size() != mesh->mesh().positions.size())
      throw std::runtime_error("input 'frames' has " + std::to_string(frames->frames().dU.size()) + " vertices, the mesh " +
                               std::to_string(mesh->mesh().positions.size()) + ": bake the frames from this mesh");
    const auto path = ctx.resolveOutputPath(ctx.params().getString("path"));
    if (path.extension() != ".glb") throw std::runtime_error(path.string() + ": SaveMesh writes glTF binaries; use a .glb name");
    writeGlb(path, mesh->mesh(), frames ? &frames->frames() : nullptr);
    ctx.recordFileWritten(path);
  });
  return t;
}

}  // namespace skg
