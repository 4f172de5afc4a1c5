#include "ResizeNode.h"

#include "ImageOps.h"
#include "graph_runtime/ComputeContext.h"
#include "graph_runtime/CostLimits.h"
#include "graph_runtime/values/ImageValue.h"

namespace skg {

NodeTypeInfo makeResizeNode() {
  NodeTypeInfo t;
  t.name = "Resize";
  t.category = "Maps";
  t.doc = "Resamples an image to a size (area filter when shrinking, bilinear or nearest when enlarging).";
  t.inputs = {{"image", {ValueType::Image}, true, false, "the image"}};
  t.outputs = {{"image", ValueType::Image, "the resized image"}};
  t.params = {
      ParamSpec::integer("width", 2048, 1, 65536, "output width"),
      ParamSpec::integer("height", 1024, 1, 65536, "output height"),
      ParamSpec::choice("filter", "smooth", {"smooth", "nearest"}, "smooth: area/bilinear; nearest: for ID and label images"),
  };
  t.kernel = std::make_shared<FunctionKernel>([](ComputeContext& ctx) {
    const ParamSet& p = ctx.params();
    const auto in = ctx.input<ImageValue>("image");
    const cv::Size size(static_cast<int>(p.getInt("width")), static_cast<int>(p.getInt("height")));
    ctx.checkCost({0.0, double(size.area()) * 4.0 * in->image().channels(), "Resize to " + sizeText(size.width, size.height),
                   "lower width and height"});
    const ResizeFilter f = p.getString("filter") == "nearest" ? ResizeFilter::Nearest : ResizeFilter::Smooth;
    ctx.setOutput("image", std::make_shared<ImageValue>(resizeImage(in->image(), size, f)));
  });
  return t;
}

}  // namespace skg
