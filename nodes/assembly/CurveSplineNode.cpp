#include "CurveSplineNode.h"

#include <opencv2/imgproc.hpp>

#include "MultiresolutionSpline.h"
#include "Regions.h"
#include "common/PartialValue.h"
#include "graph_runtime/ComputeContext.h"
#include "graph_runtime/values/LabelMapValue.h"
#include "graph_runtime/values/NormalMapValue.h"
#include "nodes/common/Parallel.h"

namespace skg {
namespace {

constexpr int kVersion = 2;  // 2: the spline as a sum of per-region shares (float rounding differs from 1)

Hash128 keyOf(std::string_view what, std::initializer_list<Hash128> parts, std::initializer_list<std::int64_t> numbers) {
  Hasher h;
  h.append(std::string_view("CurveSpline"));
  h.append(static_cast<std::int64_t>(kVersion));
  h.append(what);
  for (const Hash128& p : parts) h.append(p);
  for (std::int64_t n : numbers) h.append(n);
  return h.finish();
}

// Incremental in space (docs/architecture.md, "Partial results"): the
// curved labels, each region's share of the spline and each output tile
// are partial results keyed by what they depend on. After an edit to one
// region's map only that region's share and the tiles it reaches are
// computed again; every other tile is copied as it was.
struct SplineRun {
  int sharesComputed = 0, tilesComputed = 0, tiles = 0;
  std::vector<Hash128> tileKeys;  // carried on the output for consumers that work by tile
};

cv::Mat splineWithPartials(const ComputeContext& ctx, const Hash128& curvedKey, const cv::Mat& curved, const std::vector<cv::Mat>& images,
                           const std::vector<Hash128>& imageHashes, int levels, SplineRun& run) {
  const cv::Size size = curved.size();
  const auto weights = findOrMakePartial<SplineWeights>(ctx, keyOf("weights", {curvedKey}, {levels}), [&] {
    SplineWeights w = splineWeights(curved, levels);
    std::size_t bytes = 0;
    for (const cv::Mat& m : w.weight) bytes += m.total() * m.elemSize();
    return std::make_shared<PartialValue<SplineWeights>>(std::move(w), bytes);
  });
  std::vector<std::shared_ptr<const PartialValue<SplineShare>>> shares;
  std::vector<Hash128> shareKeys;
  for (std::size_t k = 0; k < images.size(); ++k) {
    shareKeys.push_back(keyOf("share", {curvedKey, imageHashes[k]}, {levels, static_cast<std::int64_t>(k)}));
    bool made = false;
    shares.push_back(findOrMakePartial<SplineShare>(
        ctx, shareKeys.back(),
        [&] {
          SplineShare s = splineShare(images[k], curved, static_cast<int>(k), weights->data());
          const std::size_t bytes = s.bytes();
          return std::make_shared<PartialValue<SplineShare>>(std::move(s), bytes);
        },
        &made));
    run.sharesComputed += made;
  }
  std::vector<const SplineShare*> all;
  for (const auto& s : shares) all.push_back(&s->data());
  cv::Mat out(size, CV_32FC3);
  const TileGrid grid = splineTileGrid(size);
  run.tiles = grid.count();
  run.tileKeys.resize(static_cast<std::size_t>(run.tiles));
  std::atomic<int> computed{0};
  skg::parallelFor(cv::Range(0, run.tiles), [&](const cv::Range& r) {
    for (int t = r.start; t < r.end; ++t) {
      // A tile is the sum of the shares that reach it, with the unused texels flat.
      Hasher h;
      h.append(keyOf("tile", {curvedKey}, {levels, t}));
      for (std::size_t k = 0; k < all.size(); ++k)
        if (all[k]->has(t)) h.append(shareKeys[k]);
      const cv::Rect rect = grid.rect(t);
      run.tileKeys[static_cast<std::size_t>(t)] = h.finish();
      bool made = false;
      const auto tile = findOrMakePartial<cv::Mat>(
          ctx, run.tileKeys[static_cast<std::size_t>(t)],
          [&] {
            sumSharesIntoTile(all, t, out);
            out(rect).setTo(cv::Scalar(0, 0, 1), curved(rect) < 0);
            cv::Mat copy = out(rect).clone();
            const std::size_t bytes = copy.total() * copy.elemSize();
            return std::make_shared<PartialValue<cv::Mat>>(std::move(copy), bytes);
          },
          &made);
      if (made) ++computed;
      else tile->data().copyTo(out(rect));
    }
  });
  run.tilesComputed = computed;
  return out;
}

}  // namespace

NodeTypeInfo makeCurveSplineNode() {
  NodeTypeInfo t;
  t.name = "CurveSpline";
  t.category = "Assembly";
  t.version = kVersion;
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
    // Per pixel: the resized and curved labels, the output, and per region
    // at a time its Laplacian pyramid (levels 1 and up) and a band of level 0.
    const double regions = double(labels->names().size());
    ctx.checkCost({0.0, double(size.area()) * (24.0 + regions * 34.0),
                   "CurveSpline at " + sizeText(size.width, size.height) + " with " + std::to_string(labels->names().size()) + " regions",
                   "lower width and height (or cook a --proxy)"});
    std::vector<cv::Mat> images;
    std::vector<Hash128> imageHashes;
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
      imageHashes.push_back(ctx.inputHash("regions", name));
    }
    for (const auto& e : entries)
      if (std::find(labels->names().begin(), labels->names().end(), e.first) == labels->names().end())
        throw std::runtime_error("input 'regions' entry '" + e.first + "' is not a region of the labels");

    const auto seed = static_cast<std::uint64_t>(p.getInt("seed"));
    Hasher curvedHash;
    curvedHash.append(ctx.inputHash("labels"));
    curvedHash.append(p.getFloat("amplitude"));
    curvedHash.append(p.getFloat("wavelength"));
    const Hash128 curvedKey = keyOf("curved", {curvedHash.finish()}, {size.width, size.height, static_cast<std::int64_t>(seed)});
    const auto curvedValue = findOrMakePartial<cv::Mat>(ctx, curvedKey, [&] {
      cv::Mat resized;
      cv::resize(labels->labels(), resized, size, 0, 0, cv::INTER_NEAREST);
      cv::Mat c = curveLabels(resized, seed, p.getFloat("amplitude"), p.getFloat("wavelength"));
      const std::size_t bytes = c.total() * c.elemSize();
      return std::make_shared<PartialValue<cv::Mat>>(std::move(c), bytes);
    });
    const cv::Mat& curved = curvedValue->data();
    ctx.progress(0.1);
    int levels = static_cast<int>(p.getInt("levels"));
    if (levels <= 0) levels = splineLevels(size);
    cv::Mat out;
    SplineRun run;
    if (ctx.keepsPartials()) {
      out = splineWithPartials(ctx, curvedKey, curved, images, imageHashes, levels, run);
      ctx.setReport({{"shares_computed", run.sharesComputed}, {"tiles_computed", run.tilesComputed}, {"tiles", run.tiles}});
    } else {
      // Nothing would be kept (a one-shot cook): add each share as it is made.
      out = multiresolutionSpline(images, curved, levels);
      out.setTo(cv::Scalar(0, 0, 1), curved < 0);
    }
    ctx.progress(0.95);
    auto face = std::make_shared<NormalMapValue>(std::move(out), curved >= 0);
    if (!run.tileKeys.empty()) face->setTileKeys(kSplineTile, std::move(run.tileKeys));
    ctx.setOutput("normals", std::move(face));
  });
  return t;
}

}  // namespace skg
