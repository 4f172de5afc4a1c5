#include "FlattenNode.h"

#include "Flatten.h"
#include "graph_runtime/ComputeContext.h"
#include "graph_runtime/values/NormalMapValue.h"

namespace skg {

NodeTypeInfo makeFlattenNode() {
  NodeTypeInfo t;
  t.name = "Flatten";
  t.category = "Capture";
  t.doc = "Keeps only the fine structure: rotates each normal so the mean normal of its block points to +Z.";
  t.inputs = {{"normals", {ValueType::NormalMap}, true, false, "normals of a (curved) mold"}};
  t.outputs = {{"normals", ValueType::NormalMap, "flattened normals, same mask"}};
  t.params = {ParamSpec::integer("block", 50, 3, 1001, "side of the averaging window in pixels (the paper: 50)")};
  t.kernel = std::make_shared<FunctionKernel>([](ComputeContext& ctx) {
    const auto in = ctx.input<NormalMapValue>("normals");
    cv::Mat out = flattenNormals(in->normals(), in->mask(), static_cast<int>(ctx.params().getInt("block")));
    ctx.setOutput("normals", std::make_shared<NormalMapValue>(std::move(out), in->mask()));
  });
  return t;
}

}  // namespace skg
