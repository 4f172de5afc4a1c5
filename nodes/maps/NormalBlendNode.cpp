#include "NormalBlendNode.h"

#include <opencv2/imgproc.hpp>

#include "NormalBlend.h"
#include "graph_runtime/ComputeContext.h"
#include "graph_runtime/values/ImageValue.h"
#include "graph_runtime/values/NormalMapValue.h"

namespace skg {

NodeTypeInfo makeNormalBlendNode() {
  NodeTypeInfo t;
  t.name = "NormalBlend";
  t.category = "Maps";
  t.doc = "Layers a detail normal map over a base normal map (reoriented normal mapping; whiteout and linear for comparison), "
          "e.g. grown micro-detail over an asset's own tangent-space map. Both must be in the same space and UV layout; the "
          "smaller is resampled to the larger.";
  t.inputs = {
      {"base", {ValueType::NormalMap}, true, false, "the base normal map (an asset's own map)"},
      {"detail", {ValueType::NormalMap}, true, false, "the detail to add on top"},
      {"mask", {ValueType::Image}, false, false, "optional: where the detail applies (first channel, 0-1; resampled)"},
  };
  t.outputs = {{"normals", ValueType::NormalMap, "the layered map, in the inputs' space, with the base's mask"}};
  t.params = {
      ParamSpec::choice("mode", "reoriented", {"reoriented", "whiteout", "linear"},
                        "reoriented (RNM): detail rotated onto the base; whiteout; linear: normalised sum"),
      ParamSpec::real("strength", 1.0, 0.0, 16.0, "scales the detail's slopes (0: base only)"),
  };
  t.kernel = std::make_shared<FunctionKernel>([](ComputeContext& ctx) {
    const auto base = ctx.input<NormalMapValue>("base");
    const auto detail = ctx.input<NormalMapValue>("detail");
    const auto mask = ctx.optionalInput<ImageValue>("mask");
    if (base->space() != detail->space())
      throw std::runtime_error(std::string("input 'base' is a ") + normalSpaceName(base->space()) + " map and 'detail' a " +
                               normalSpaceName(detail->space()) + " one: convert one (TangentSpaceBake) so both are in one space");
    const cv::Size size(std::max(base->normals().cols, detail->normals().cols), std::max(base->normals().rows, detail->normals().rows));
    const cv::Mat b = resizeNormals(base->normals(), size), d = resizeNormals(detail->normals(), size);
    cv::Mat weight;
    if (mask) {
      cv::Mat first;
      cv::extractChannel(mask->image(), first, 0);
      cv::resize(first, weight, size, 0, 0, cv::INTER_LINEAR);
    }
    const std::string mode = ctx.params().getString("mode");
    const NormalBlendMode m = mode == "whiteout" ? NormalBlendMode::Whiteout : mode == "linear" ? NormalBlendMode::Linear : NormalBlendMode::Reoriented;
    cv::Mat out = blendNormals(b, d, m, static_cast<float>(ctx.params().getFloat("strength")), weight);
    cv::Mat outMask;
    if (base->hasMask()) cv::resize(base->mask(), outMask, size, 0, 0, cv::INTER_NEAREST);
    ctx.setOutput("normals", std::make_shared<NormalMapValue>(std::move(out), std::move(outMask), base->space()));
  });
  return t;
}

}  // namespace skg
