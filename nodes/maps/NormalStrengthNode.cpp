#include "NormalStrengthNode.h"

#include "NormalBlend.h"
#include "graph_runtime/ComputeContext.h"
#include "graph_runtime/values/NormalMapValue.h"

namespace skg {

NodeTypeInfo makeNormalStrengthNode() {
  NodeTypeInfo t;
  t.name = "NormalStrength";
  t.category = "Maps";
  t.doc = "Scales a normal map's slopes: normalize(s x, s y, z); 0 flattens, 1 keeps, 2 doubles.";
  t.inputs = {{"normals", {ValueType::NormalMap}, true, false, "the normal map"}};
  t.outputs = {{"normals", ValueType::NormalMap, "the scaled map (same space and mask)"}};
  t.params = {ParamSpec::real("strength", 1.0, 0.0, 16.0, "slope scale")};
  t.kernel = std::make_shared<FunctionKernel>([](ComputeContext& ctx) {
    const auto in = ctx.input<NormalMapValue>("normals");
    cv::Mat out = scaleNormalStrength(in->normals(), static_cast<float>(ctx.params().getFloat("strength")));
    ctx.setOutput("normals", std::make_shared<NormalMapValue>(std::move(out), in->mask(), in->space()));
  });
  return t;
}

}  // namespace skg
