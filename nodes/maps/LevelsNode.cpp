#include "LevelsNode.h"

#include "ImageOps.h"
#include "graph_runtime/ComputeContext.h"
#include "graph_runtime/values/ImageValue.h"

namespace skg {

NodeTypeInfo makeLevelsNode() {
  NodeTypeInfo t;
  t.name = "Levels";
  t.category = "Maps";
  t.doc = "Levels per colour channel (alpha untouched): input range, gamma, output range.";
  t.inputs = {{"image", {ValueType::Image}, true, false, "the image"}};
  t.outputs = {{"image", ValueType::Image, "the adjusted image"}};
  t.params = {
      ParamSpec::real("in_low", 0.0, -1e6, 1e6, "input value mapped to out_low"),
      ParamSpec::real("in_high", 1.0, -1e6, 1e6, "input value mapped to out_high (above in_low)"),
      ParamSpec::real("gamma", 1.0, 0.01, 100.0, "midtone gamma (> 1 brightens)"),
      ParamSpec::real("out_low", 0.0, -1e6, 1e6, "output for in_low and below"),
      ParamSpec::real("out_high", 1.0, -1e6, 1e6, "output for in_high and above"),
  };
  t.kernel = std::make_shared<FunctionKernel>([](ComputeContext& ctx) {
    const ParamSet& p = ctx.params();
    const Levels l{p.getFloat("in_low"), p.getFloat("in_high"), p.getFloat("gamma"), p.getFloat("out_low"), p.getFloat("out_high")};
    if (!(l.inHigh > l.inLow))
      throw std::runtime_error("parameter 'in_high' (" + std::to_string(l.inHigh) + ") must be above 'in_low' (" + std::to_string(l.inLow) + ")");
    ctx.setOutput("image", std::make_shared<ImageValue>(applyLevels(ctx.input<ImageValue>("image")->image(), l)));
  });
  return t;
}

}  // namespace skg
