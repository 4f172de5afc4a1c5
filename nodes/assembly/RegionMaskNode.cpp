#include "RegionMaskNode.h"

#include <algorithm>

#include <opencv2/imgproc.hpp>

#include "Regions.h"
#include "graph_runtime/ComputeContext.h"
#include "graph_runtime/CostLimits.h"
#include "graph_runtime/values/ImageValue.h"
#include "graph_runtime/values/LabelMapValue.h"

namespace skg {

NodeTypeInfo makeRegionMaskNode() {
  NodeTypeInfo t;
  t.name = "RegionMask";
  t.category = "Assembly";
  t.doc = "Face regions from named points on the albedo map: each used texel joins its nearest point's region (weighted Voronoi).";
  t.inputs = {{"albedo", {ValueType::Image}, true, false,
               "an image in the head's UV space; with 4 channels, alpha > 0.5 marks the texels the UV islands use"}};
  t.outputs = {
      {"labels", ValueType::LabelMap, "a region index per texel (-1 = none) and the region names, at the albedo's size "
                                      "(a label image: SaveImage writes the indices as grey levels)"},
      {"id_map", ValueType::Image, "a colour ID map at id_width x id_height: one distinct colour a region, black where no "
                                   "region (write as 8-bit PNG; the colours are in docs/interop.md)"},
  };
  t.params = {ParamSpec::points("points", defaultRegionPoints(),
                                "named points in UV [0,1]^2 (v up); points sharing a name form one region; weight > 1 grows a point's cell"),
              ParamSpec::integer("id_width", 4096, 16, 16384, "ID map width (the face map's)").asResolution(),
              ParamSpec::integer("id_height", 2048, 16, 16384, "ID map height").asResolution()};
  t.kernel = std::make_shared<FunctionKernel>([](ComputeContext& ctx) {
    const cv::Mat& albedo = ctx.input<ImageValue>("albedo")->image();
    const auto& points = ctx.params().getPoints("points");
    if (points.empty()) throw std::runtime_error("parameter 'points': at least one point is needed");
    for (const auto& p : points)
      if (p.position.x < 0 || p.position.x > 1 || p.position.y < 0 || p.position.y > 1)
        throw std::runtime_error("parameter 'points': '" + p.name + "' lies outside UV [0,1]^2");
    cv::Mat used;
    if (albedo.channels() == 4) {
      cv::Mat alpha;
      cv::extractChannel(albedo, alpha, 3);
      used = alpha > 0.5f;
    }
    const auto names = regionNamesOf(points);
    const cv::Size idSize(static_cast<int>(ctx.params().getInt("id_width")), static_cast<int>(ctx.params().getInt("id_height")));
    ctx.checkCost({0.0, double(idSize.area()) * 17.0, "RegionMask ID map at " + sizeText(idSize.width, idSize.height),
                   "lower id_width and id_height (or cook a --proxy)"});
    ctx.setOutput("labels", std::make_shared<LabelMapValue>(voronoiLabels(points, names, albedo.size(), used), names));
    // The ID map's own Voronoi at its size, for crisp borders.
    cv::Mat usedAtIdSize;
    if (!used.empty()) cv::resize(used, usedAtIdSize, idSize, 0, 0, cv::INTER_NEAREST);
    ctx.setOutput("id_map", std::make_shared<ImageValue>(regionIdImage(voronoiLabels(points, names, idSize, usedAtIdSize), names.size())));
  });
  return t;
}

NodeTypeInfo makeRegionSelectNode() {
  NodeTypeInfo t;
  t.name = "RegionSelect";
  t.category = "Assembly";
  t.doc = "One region of a label map as a mask, grown by a margin: the coverage over which Synthesize grows that region.";
  t.inputs = {{"labels", {ValueType::LabelMap}, true, false, "the regions"}};
  t.outputs = {{"mask", ValueType::Image, "1 inside the region (and its margin), 0 elsewhere"}};
  t.params = {
      ParamSpec::text("region", "forehead", "the region's name"),
      ParamSpec::integer("margin", 160, 0, 4096, "texels added around the region (at the mask's size): cover CurveSpline's amplitude plus its widest blend").asResolution(),
      ParamSpec::integer("width", 4096, 16, 16384, "mask width (the grown map's)").asResolution(),
      ParamSpec::integer("height", 2048, 16, 16384, "mask height").asResolution(),
  };
  t.kernel = std::make_shared<FunctionKernel>([](ComputeContext& ctx) {
    const auto labels = ctx.input<LabelMapValue>("labels");
    const std::string& name = ctx.params().getString("region");
    const auto& names = labels->names();
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) {
      std::string known;
      for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
      throw std::runtime_error("parameter 'region': no region '" + name + "' (the labels have: " + known + ")");
    }
    const cv::Size size(static_cast<int>(ctx.params().getInt("width")), static_cast<int>(ctx.params().getInt("height")));
    ctx.checkCost({0.0, double(size.area()) * 14.0, "RegionSelect at " + sizeText(size.width, size.height),
                   "lower width and height (or cook a --proxy)"});
    cv::Mat resized;
    cv::resize(labels->labels(), resized, size, 0, 0, cv::INTER_NEAREST);
    cv::Mat mask;
    regionMask(resized, static_cast<int>(it - names.begin()), static_cast<int>(ctx.params().getInt("margin"))).convertTo(mask, CV_32F, 1.0 / 255.0);
    ctx.setOutput("mask", std::make_shared<ImageValue>(mask));
  });
  return t;
}

}  // namespace skg
