#include "HeightFromNormalsNode.h"

#include "HeightFromNormals.h"
#include "graph_runtime/ComputeContext.h"
#include "graph_runtime/CostLimits.h"
#include "graph_runtime/values/ImageValue.h"
#include "graph_runtime/values/NormalMapValue.h"
#include "graph_runtime/values/ReportValue.h"

namespace skg {

NodeTypeInfo makeHeightFromNormalsNode() {
  NodeTypeInfo t;
  t.name = "HeightFromNormals";
  t.category = "Maps";
  t.doc = "Integrates a normal map into height (Poisson, DCT; mask-aware, no border ringing): a 0-1 height map, a displacement "
          "map in millimetres (midlevel 0) and a cavity map.";
  t.inputs = {{"normals", {ValueType::NormalMap}, true, false, "the normal map (its mask, if any, bounds the integration)"}};
  t.outputs = {
      {"height", ValueType::Image, "height scaled to 0-1 over the map's range (the report gives the range in mm)"},
      {"displacement", ValueType::Image, "height in millimetres, midlevel 0 (write as float EXR)"},
      {"cavity", ValueType::Image, "0.5 flat, darker in pits and furrows, lighter on ridges"},
      {"report", ValueType::Report, "min_mm, max_mm, texel_mm"},
  };
  t.params = {
      ParamSpec::real("texel_mm", 0.05, 1e-6, 1000.0, "the width of one texel on the skin, in millimetres"),
      ParamSpec::real("cavity_radius", 4.0, 0.5, 256.0, "texels: relief finer than this counts as cavity"),
  };
  t.kernel = std::make_shared<FunctionKernel>([](ComputeContext& ctx) {
    const auto in = ctx.input<NormalMapValue>("normals");
    const cv::Size size = in->normals().size();
    // Slopes, divergence, its spectrum and the height (float each), the cavity's blur.
    ctx.checkCost({double(size.area()) * 40e-9, double(size.area()) * 4.0 * 9.0,
                   "HeightFromNormals at " + sizeText(size.width, size.height), "lower the normal map's size"});
    HeightOptions o;
    o.texelMm = ctx.params().getFloat("texel_mm");
    o.cavityRadius = ctx.params().getFloat("cavity_radius");
    HeightMaps h = heightFromNormals(in->normals(), in->mask(), o);
    const double range = h.maxMm - h.minMm;
    cv::Mat unit;
    h.heightMm.convertTo(unit, CV_32F, range > 0 ? 1.0 / range : 0.0, range > 0 ? -h.minMm / range : 0.5);
    if (in->hasMask()) unit.setTo((0.0 - h.minMm) / (range > 0 ? range : 1.0), in->mask() == 0);
    ctx.setOutput("height", std::make_shared<ImageValue>(std::move(unit)));
    ctx.setOutput("displacement", std::make_shared<ImageValue>(std::move(h.heightMm)));
    ctx.setOutput("cavity", std::make_shared<ImageValue>(std::move(h.cavity)));
    ctx.setOutput("report", std::make_shared<ReportValue>(nlohmann::json{{"min_mm", h.minMm}, {"max_mm", h.maxMm}, {"texel_mm", o.texelMm}}));
  });
  return t;
}

}  // namespace skg
