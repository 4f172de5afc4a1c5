#include "LoadMeshNode.h"

#include "MeshFile.h"
#include "graph_runtime/ComputeContext.h"

namespace skg {

NodeTypeInfo makeLoadMeshNode() {
  NodeTypeInfo t;
  t.name = "LoadMesh";
  t.category = "Mesh";
  t.doc = "Reads a mesh (OBJ, glTF/GLB, FBX, PLY...) with one UV set; triangulated, identical vertices joined, normals computed when absent.";
  t.outputs = {{"mesh", ValueType::Mesh, "positions, normals, one UV set (v up), triangles"}};
  t.params = {
      ParamSpec::file("path", "", FileRole::Read, "mesh file; relative paths resolve against the graph's folder",
                      "Meshes (*.obj *.gltf *.glb *.fbx *.ply *.dae)"),
      ParamSpec::integer("uv_set", 0, 0, 7, "which UV channel to keep"),
      ParamSpec::real("scale", 1.0, 1e-6, 1e6, "uniform scale, applied after centring"),
      ParamSpec::boolean("centre", false, "move the bounding box's centre to the origin"),
      ParamSpec::boolean("flip_v", false,
                         "v -> 1 - v after import, for assets whose textures use the other UV origin than their format "
                         "(symptom: the lips' colour on the chin)"),
  };
  t.kernel = std::make_shared<FunctionKernel>([](ComputeContext& ctx) {
    const ParamSet& p = ctx.params();
    MeshLoadOptions o;
    o.uvSet = static_cast<unsigned>(p.getInt("uv_set"));
    o.scale = static_cast<float>(p.getFloat("scale"));
    o.centre = p.getBool("centre");
    o.flipV = p.getBool("flip_v");
    MeshImportLimits limits;
    limits.maxSeconds = ctx.limits().maxSeconds;
    limits.maxBytes = ctx.limits().maxBytes;
    limits.poll = [&ctx] { ctx.checkCancelled(); };
    ctx.setOutput("mesh", std::make_shared<MeshValue>(loadMeshFile(ctx.resolveInputPath(p.getString("path")), o, limits)));
  });
  return t;
}

}  // namespace skg
