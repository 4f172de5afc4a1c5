#include "PickPhotoNode.h"

#include "graph_runtime/ComputeContext.h"
#include "graph_runtime/values/ImageValue.h"
#include "graph_runtime/values/PhotoSetValue.h"

namespace skg {

NodeTypeInfo makePickPhotoNode() {
  NodeTypeInfo t;
  t.name = "PickPhoto";
  t.category = "Capture";
  t.doc = "One photograph of a PhotoSet, as an image (already divided by its light's intensity).";
  t.inputs = {{"photos", {ValueType::PhotoSet}, true, false, "the photographs"}};
  t.outputs = {{"image", ValueType::Image, "the chosen photograph"}};
  t.params = {ParamSpec::integer("index", 0, 0, 10000, "which photograph, in light order")};
  t.kernel = std::make_shared<FunctionKernel>([](ComputeContext& ctx) {
    const auto photos = ctx.input<PhotoSetValue>("photos");
    const auto index = static_cast<std::size_t>(ctx.params().getInt("index"));
    if (index >= photos->images().size())
      throw std::runtime_error("parameter 'index': " + std::to_string(index) + " is past the last photograph (" +
                               std::to_string(photos->images().size() - 1) + ")");
    ctx.setOutput("image", std::make_shared<ImageValue>(photos->images()[index]));
  });
  return t;
}

}  // namespace skg
