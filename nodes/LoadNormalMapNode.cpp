#include "LoadNormalMapNode.h"

#include "graph_runtime/ComputeContext.h"
#include "graph_runtime/values/NormalMapValue.h"
#include "io/ImageParams.h"

namespace skg {

NodeTypeInfo makeLoadNormalMapNode() {
  NodeTypeInfo t;
  t.name = "LoadNormalMap";
  t.category = "Input";
  t.doc = "Reads a normal map file: (n+1)/2-encoded integer files or raw float EXR.";
  t.outputs = {{"normals", ValueType::NormalMap, "unit normals, OpenGL convention (+Y up)"}};
  t.params = {
      ParamSpec::file("path", "", FileRole::Read, "normal map file; relative paths resolve against the graph's folder",
                      kImageFileFilter),
      ParamSpec::choice("convention", "opengl", normalConventionOptions(), "the file's Y convention: opengl (+Y up) or directx (-Y)"),
      ParamSpec::choice("encoding", "auto", {"auto", "encoded", "raw"},
                        "auto: integer files hold (n+1)/2, float files raw xyz"),
      ParamSpec::choice("space", "texture", {"texture", "tangent"},
                        "texture: UV-aligned (captures, grown maps); tangent: a MikkTSpace map baked for a mesh (docs/interop.md)"),
  };
  t.kernel = std::make_shared<FunctionKernel>([](ComputeContext& ctx) {
    const auto path = ctx.resolveInputPath(ctx.params().getString("path"));
    ImageReadInfo info;
    const cv::Mat pixels = readImageFile(path, ColorSpace::Linear, &info, ctx.limits().maxBytes);
    if (pixels.channels() < 3)
      throw std::runtime_error(path.string() + ": a normal map needs 3 channels, the file has " + std::to_string(pixels.channels()));
    const std::string enc = ctx.params().getString("encoding");
    const bool raw = enc == "raw" || (enc == "auto" && info.fileIsFloat);
    const NormalConvention conv = normalConventionFromOption(ctx.params().getString("convention"));
    cv::Mat normals = raw ? normalizeNormals(pixels, conv) : decodeNormals(pixels, conv);
    const NormalSpace space = ctx.params().getString("space") == "tangent" ? NormalSpace::Tangent : NormalSpace::Texture;
    ctx.setOutput("normals", std::make_shared<NormalMapValue>(std::move(normals), cv::Mat(), space));
  });
  return t;
}

}  // namespace skg
