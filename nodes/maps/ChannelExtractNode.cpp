#include "ChannelExtractNode.h"

#include "ImageOps.h"
#include "graph_runtime/ComputeContext.h"
#include "graph_runtime/values/ImageValue.h"

namespace skg {

NodeTypeInfo makeChannelExtractNode() {
  NodeTypeInfo t;
  t.name = "ChannelExtract";
  t.category = "Maps";
  t.doc = "One channel of an image as a grey image (unpacking a packed texture).";
  t.inputs = {{"image", {ValueType::Image}, true, false, "the image"}};
  t.outputs = {{"image", ValueType::Image, "the channel, one channel"}};
  t.params = {ParamSpec::choice("channel", "r", {"r", "g", "b", "a"}, "which channel")};
  t.kernel = std::make_shared<FunctionKernel>([](ComputeContext& ctx) {
    const auto in = ctx.input<ImageValue>("image");
    const std::string c = ctx.params().getString("channel");
    const int index = c == "g" ? 1 : c == "b" ? 2 : c == "a" ? 3 : 0;
    if (index >= in->image().channels())
      throw std::runtime_error("parameter 'channel' is '" + c + "' but the image has " + std::to_string(in->image().channels()) + " channels");
    ctx.setOutput("image", std::make_shared<ImageValue>(extractChannel(in->image(), index)));
  });
  return t;
}

}  // namespace skg
