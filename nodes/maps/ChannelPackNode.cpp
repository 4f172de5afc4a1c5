#include "ChannelPackNode.h"

#include "ImageOps.h"
#include "graph_runtime/ComputeContext.h"
#include "graph_runtime/values/ImageValue.h"

namespace skg {

NodeTypeInfo makeChannelPackNode() {
  NodeTypeInfo t;
  t.name = "ChannelPack";
  t.category = "Maps";
  t.doc = "Packs one channel of up to four images into R, G, B, A (e.g. cavity, roughness and height in one texture); "
          "unconnected channels take 'fill'; all are resampled to the first connected one's size.";
  const char* names[4] = {"r", "g", "b", "a"};
  for (const char* n : names) t.inputs.push_back({n, {ValueType::Image}, false, false, std::string("source of ") + n});
  t.outputs = {{"image", ValueType::Image, "the packed image (channels: up to the last connected one, at least 1)"}};
  for (const char* n : names)
    t.params.push_back(ParamSpec::integer(std::string(n) + "_channel", 0, 0, 3, std::string("which channel of input '") + n + "'"));
  t.params.push_back(ParamSpec::real("fill", 0.0, -1e6, 1e6, "value of unconnected channels"));
  t.kernel = std::make_shared<FunctionKernel>([names](ComputeContext& ctx) {
    std::vector<ChannelSource> sources;
    int last = -1;
    for (int i = 0; i < 4; ++i) {
      const auto in = ctx.optionalInput<ImageValue>(names[i]);
      const int channel = static_cast<int>(ctx.params().getInt(std::string(names[i]) + "_channel"));
      if (in && channel >= in->image().channels())
        throw std::runtime_error("parameter '" + std::string(names[i]) + "_channel' is " + std::to_string(channel) + " but input '" +
                                 names[i] + "' has " + std::to_string(in->image().channels()) + " channels");
      sources.push_back({in ? in->image() : cv::Mat(), channel});
      if (in) last = i;
    }
    if (last < 0) throw std::runtime_error("no input is connected: connect at least one of r, g, b, a");
    sources.resize(last + 1);
    ctx.setOutput("image", std::make_shared<ImageValue>(packChannels(sources, ctx.params().getFloat("fill"))));
  });
  return t;
}

}  // namespace skg
