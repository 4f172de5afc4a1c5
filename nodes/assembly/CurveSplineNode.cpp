#include "CurveSplineNode.h"

#include <opencv2/imgproc.hpp>

#include "MultiresolutionSpline.h"
#include "Regions.h"
#include "graph_runtime/ComputeContext.h"
#include "graph_runtime/values/LabelMapValue.h"
#include "graph_runtime/values/NormalMapValue.h"

namespace skg {

NodeTypeInfo makeCurveSplineNode() {
  NodeTypeInfo t;
  t.name = "CurveSpline";
  t.category = "Assembly";
  t.farmJob = true;
  t.doc = "Joins one grown normal map per region into the face map: boundaries become random curves, hidden by a Burt-Adelson multiresolution spline.";
  t.inputs = {
      {"labels", {ValueType::LabelMap}, true, false, "the regions (RegionMask)"},
      {"regions", {ValueType::NormalMap}, true, true, "one normal map per region, keyed by the region's name, at the output size"},
  };
  t.outputs = {{"normals", ValueType::NormalMap, "the face normal map (mask = texels the UV islands use)"}};
  t.params = {
      ParamSpec::integer("width", 4096, 16, 16384, "face map width").asResolution(),
      ParamSpec::integer("height", 2048, 16, 16384, "face map height").asResolution(),
      ParamSpec::integer("seed", 1, 0, 1000000000, "seed of the random curves"),
      ParamSpec::real("amplitude", 48.0, 0.0, 1024.0, "how far (texels) the curves wander from the straight boundaries").asResolution(),
      ParamSpec::real("wavelength", 256.0, 4.0, 16384.0, "the curves' wavelength (texels)").asResolution(),
      ParamSpec::integer("levels", 0, 0, 10, "pyramid levels of the spline (0 = automatic)"),
  };
  t.kernel = std::make_shared<FunctionKernel>([](ComputeContext& ctx) {
    const ParamSet& p = ctx.params();
    const auto labels = ctx.input<LabelMapValue>("labels");
    const cv::Size size(static_cast<int>(p.getInt("width")), static_cast<int>(p.getInt("height")));
    const auto entries = ctx.multiInput("regions");
    // Per pixel: the resized and curved labels, and per region its mask and
    // the Laplacian pyramids (4/3 of the image) of its map and mask.
    const double regions = double(labels->names().size());
    ctx.checkCost({0.0, double(size.area()) * (24.0 + regions * 34.0),
                   "CurveSpline at " + sizeText(size.width, size.height) + " with " + std::to_string(labels->names().size()) + " regions",
                   "lower width and height (or cook a --proxy)"});
    std::vector<cv::Mat> images;
    cv::Mat resized;
    cv::resize(labels->labels(), resized, size, 0, 0, cv::INTER_NEAREST);
    const cv::Mat curved = curveLabels(resized, static_cast<std::uint64_t>(p.getInt("seed")), p.getFloat("amplitude"), p.getFloat("wavelength"));
    ctx.progress(0.1);
    for (std::size_t k = 0; k < labels->names().size(); ++k) {
      const std::string& name = labels->names()[k];
      auto it = std::find_if(entries.begin(), entries.end(), [&](const auto& e) { return e.first == name; });
      if (it == entries.end()) throw std::runtime_error("input 'regions' has no entry '" + name + "': link one normal map per region, keyed by its name");
      const auto nm = std::static_pointer_cast<const NormalMapValue>(it->second);
      if (nm->normals().size() != size)
        throw std::runtime_error("input 'regions' entry '" + name + "' is " + std::to_string(nm->normals().cols) + "x" +
                                 std::to_string(nm->normals().rows) + ", the face map " + std::to_string(size.width) + "x" +
                                 std::to_string(size.height));
      images.push_back(nm->normals());
    }
    for (const auto& e : entries)
      if (std::find(labels->names().begin(), labels->names().end(), e.first) == labels->names().end())
        throw std::runtime_error("input 'regions' entry '" + e.first + "' is not a region of the labels");
    cv::Mat out = multiresolutionSpline(images, curved, static_cast<int>(p.getInt("levels")));
    ctx.progress(0.95);
    cv::Mat used = curved >= 0;
    out.setTo(cv::Scalar(0, 0, 1), curved < 0);
    ctx.setOutput("normals", std::make_shared<NormalMapValue>(std::move(out), used));
  });
  return t;
}

}  // namespace skg
