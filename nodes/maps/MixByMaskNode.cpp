#include "MixByMaskNode.h"

#include "ImageOps.h"
#include "graph_runtime/ComputeContext.h"
#include "graph_runtime/values/ImageValue.h"

namespace skg {

NodeTypeInfo makeMixByMaskNode() {
  NodeTypeInfo t;
  t.name = "MixByMask";
  t.category = "Maps";
  t.doc = "a where the mask is 0, b where it is 1, blended between (b and the mask are resampled to a's size).";
  t.inputs = {
      {"a", {ValueType::Image}, true, false, "shown where the mask is 0"},
      {"b", {ValueType::Image}, true, false, "shown where the mask is 1 (same channel count as a)"},
      {"mask", {ValueType::Image}, true, false, "first channel, 0-1"},
  };
  t.outputs = {{"image", ValueType::Image, "the mix, at a's size"}};
  t.kernel = std::make_shared<FunctionKernel>([](ComputeContext& ctx) {
    const auto a = ctx.input<ImageValue>("a"), b = ctx.input<ImageValue>("b"), m = ctx.input<ImageValue>("mask");
    if (a->image().channels() != b->image().channels())
      throw std::runtime_error("input 'a' has " + std::to_string(a->image().channels()) + " channels and 'b' " +
                               std::to_string(b->image().channels()) + ": they must match");
    ctx.setOutput("image", std::make_shared<ImageValue>(mixByMask(a->image(), b->image(), m->image())));
  });
  return t;
}

}  // namespace skg
