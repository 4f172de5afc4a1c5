#include "SynthesizeNode.h"

#include "PatchSynthesis.h"
#include "WeiLevoy.h"
#include "common/NormalMaps.h"
#include "graph_runtime/ComputeContext.h"
#include "graph_runtime/values/ImageValue.h"
#include "graph_runtime/values/NormalMapValue.h"

#include <opencv2/imgproc.hpp>

namespace skg {
namespace {

// Seconds per Wei-Levoy distance term (estimateWeiLevoyWork), measured on the
// benchmark machine (bench/, 2 cores; the search runs on one):
// bench_synthesis --benchmark_filter=CostCalibration gives 0.41 ns exhaustive
// and 0.54 ns TSVQ; cooks of the default mold gave 0.34-0.45 ns.
constexpr double kSecondsPerDistanceTerm = 0.4e-9;

// The exemplar resampled by `scale` (area filter, renormalised; the mask by
// nearest texel): coarser texels, the same structures.
std::pair<cv::Mat, cv::Mat> resampledExemplar(const NormalMapValue& e, double scale) {
  if (scale >= 1.0) return {e.normals(), e.mask()};
  const cv::Size size(std::max(8, int(std::lround(e.normals().cols * scale))), std::max(8, int(std::lround(e.normals().rows * scale))));
  cv::Mat n, m;
  cv::resize(e.normals(), n, size, 0, 0, cv::INTER_AREA);
  renormalize(n);
  if (!e.mask().empty()) cv::resize(e.mask(), m, size, 0, 0, cv::INTER_NEAREST);
  return {n, m};
}

cv::Mat coverageMask(const ImageValue* coverage, int width, int height) {
  if (!coverage) return {};
  const cv::Mat& img = coverage->image();
  if (img.cols != width || img.rows != height)
    throw std::runtime_error("input 'coverage' is " + std::to_string(img.cols) + "x" + std::to_string(img.rows) +
                             ", the output " + std::to_string(width) + "x" + std::to_string(height) + ": they must match");
  cv::Mat first;
  cv::extractChannel(img, first, 0);
  return first > 0.5f;
}

}  // namespace

NodeTypeInfo makeSynthesizeNode() {
  NodeTypeInfo t;
  t.name = "Synthesize";
  t.category = "Synthesis";
  t.farmJob = true;
  t.version = 3;  // 2: wei_levoy's coherence term (default 5; 0 is the version-1 result); 3: patch seams keep their walls, small exemplars also half-turned (half_turn)
  t.doc = "Grows a small captured normal map into a large one with the same pores, cells and furrows, without repetition.";
  t.inputs = {
      {"exemplar", {ValueType::NormalMap}, true, false, "the captured normal map (its mask, if any, is respected)"},
      {"coverage", {ValueType::Image}, false, false, "optional mask of the output size: grow only where it is > 0.5, outward from seed_point"},
  };
  t.outputs = {{"normals", ValueType::NormalMap, "the grown normal map (mask = coverage when given)"}};
  t.params = {
      ParamSpec::choice("method", "patch", {"patch", "wei_levoy"},
                        "patch: fast patch-based quilting for production sizes; wei_levoy: the paper's pixel-based multiresolution method"),
      ParamSpec::choice("search", "tsvq", {"tsvq", "exhaustive"}, "wei_levoy: tree-structured vector quantisation, or the exact search")
          .shownWhen("method", {"wei_levoy"}),
      ParamSpec::integer("width", 1024, 16, 16384, "output width, pixels").asResolution(),
      ParamSpec::integer("height", 1024, 16, 16384, "output height, pixels").asResolution(),
      ParamSpec::integer("seed", 1, 0, 1000000000, "random seed: the same seed gives the same output, bit for bit"),
      ParamSpec::integer("levels", 0, 0, 8, "wei_levoy: pyramid levels (0 = automatic)").shownWhen("method", {"wei_levoy"}),
      ParamSpec::integer("neighborhood", 7, 3, 15, "wei_levoy: side of the causal neighbourhood on the current level (odd)")
          .shownWhen("method", {"wei_levoy"}),
      ParamSpec::real("coherence", 5.0, 0.0, 100.0,
                      "wei_levoy: how strongly pixels continue their neighbours' sources (Ashikhmin coherence; 0 = the paper's "
                      "method, which loses most pores)")
          .shownWhen("method", {"wei_levoy"}),
      ParamSpec::integer("patch", 32, 8, 256, "patch: patch side in pixels (larger keeps bigger structures whole)")
          .asResolution()
          .labelled("Patch (px)")
          .shownWhen("method", {"patch"}),
      ParamSpec::choice("half_turn", "auto", {"auto", "off", "on"},
                        "patch: also take patches from the exemplar turned by 180 degrees (auto: when it is at most four patches across "
                        "and looks the same turned; off for relief with a direction)")
          .shownWhen("method", {"patch"}),
      ParamSpec::real("exemplar_scale", 1.0, 0.05, 1.0,
                      "resample the exemplar by this factor first (< 1: coarser texels, e.g. a proxy cook's quarter resolution)")
          .asResolution(),
      ParamSpec::boolean("tileable", false, "the output wraps seamlessly"),
      ParamSpec::vec2("seed_point", {0.5, 0.5}, "with coverage: where growth starts, in [0,1]^2 of the output"),
  };
  t.kernel = std::make_shared<FunctionKernel>([](ComputeContext& ctx) {
    const ParamSet& p = ctx.params();
    const auto [exemplarNormals, exemplarMask] = resampledExemplar(*ctx.input<NormalMapValue>("exemplar"), p.getFloat("exemplar_scale"));
    const int width = static_cast<int>(p.getInt("width")), height = static_cast<int>(p.getInt("height"));
    const auto coverageValue = ctx.optionalInput<ImageValue>("coverage");
    const cv::Mat coverage = coverageMask(coverageValue.get(), width, height);
    auto progress = [&ctx](double f) { ctx.progress(f); };
    cv::Mat out;
    if (p.getString("method") == "wei_levoy") {
      if (p.getInt("neighborhood") % 2 == 0) throw std::runtime_error("parameter 'neighborhood' must be odd");
      WeiLevoyOptions o;
      o.width = width;
      o.height = height;
      o.seed = static_cast<std::uint64_t>(p.getInt("seed"));
      o.levels = static_cast<int>(p.getInt("levels"));
      o.neighborhood = static_cast<int>(p.getInt("neighborhood"));
      o.coherence = p.getFloat("coherence");
      o.search = p.getString("search") == "exhaustive" ? NeighborhoodSearch::Exhaustive : NeighborhoodSearch::Tsvq;
      o.tileable = p.getBool("tileable");
      o.coverage = coverage;
      o.progress = progress;
      const WeiLevoyWork work = estimateWeiLevoyWork(exemplarNormals.size(), o);
      ctx.checkCost({work.distanceTerms * kSecondsPerDistanceTerm, work.bytes,
                     "Wei-Levoy synthesis (search=" + p.getString("search") + ", " + sizeText(width, height) + " from a " +
                         sizeText(exemplarNormals.cols, exemplarNormals.rows) + " exemplar)",
                     "lower width and height, shrink the exemplar (exemplar_scale), or use search=tsvq or method=patch"});
      out = synthesizeWeiLevoy(exemplarNormals, exemplarMask, o);
    } else {
      PatchSynthesisOptions o;
      o.width = width;
      o.height = height;
      o.seed = static_cast<std::uint64_t>(p.getInt("seed"));
      o.patch = static_cast<int>(p.getInt("patch"));
      o.tileable = p.getBool("tileable");
      const std::string halfTurn = p.getString("half_turn");
      o.halfTurn = halfTurn == "on"    ? PatchSynthesisOptions::HalfTurn::On
                   : halfTurn == "off" ? PatchSynthesisOptions::HalfTurn::Off
                                       : PatchSynthesisOptions::HalfTurn::Auto;
      o.coverage = coverage;
      const glm::dvec2 sp = p.getVec2("seed_point");
      o.seedPoint = cv::Point2d(sp.x, sp.y);
      o.progress = progress;
      // The output, its source map and seam costs, and the coverage mask.
      ctx.checkCost({0.0, double(width) * double(height) * 44.0, "patch synthesis at " + sizeText(width, height),
                     "lower width and height (or cook a --proxy)"});
      const int side = std::min(exemplarNormals.cols, exemplarNormals.rows);
      if (o.patch > side)
        throw std::runtime_error("parameter 'patch' (" + std::to_string(o.patch) + ") is larger than the exemplar (" + std::to_string(side) + " px)");
      out = synthesizePatches(exemplarNormals, exemplarMask, o);
    }
    ctx.setOutput("normals", std::make_shared<NormalMapValue>(std::move(out), coverage));
  });
  return t;
}

}  // namespace skg
