// Incremental recompute in space: after an edit to one region's growth,
// CurveSpline computes that region's share and the tiles it reaches only,
// and the face map is the same, to the bit, as a cook from nothing, either
// keeping partial results or not (skingraph-cook's one-shot path).
#include <gtest/gtest.h>

#include "BuiltinNodes.h"
#include "graph_runtime/Proxy.h"
#include "graph_runtime/Runtime.h"
#include "graph_runtime/values/NormalMapValue.h"

using namespace skg;

namespace {

struct SplineCook {
  cv::Mat normals;
  nlohmann::json report;
};

SplineCook cookSpline(Evaluator& evaluator, const Graph& graph) {
  const CookResult r = evaluator.cook(graph, {"spline"});
  EXPECT_TRUE(r.ok);
  if (!r.ok) return {};
  const auto face = std::static_pointer_cast<const NormalMapValue>(r.results.at("spline")->outputs.at(0));
  return {face->normals(), r.nodes.at("spline").report};
}

bool identical(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0.0 &&
         std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

}  // namespace

TEST(CurveSplineIncremental, AnEditToOneRegionRecomputesItsShareAndTheTilesItReachesAndMatchesAFullCook) {
  NodeRegistry registry;
  registerBuiltinNodes(registry);
  // The default face at a quarter of its size (1024 x 512, 32 tiles).
  Graph graph = proxyGraph(loadGraph(std::filesystem::path(SKINGRAPH_PRESETS) / "full_face.json", registry), 0.25);
  MemoryCache cache(4ull << 30);
  Evaluator incremental(cache);
  const SplineCook first = cookSpline(incremental, graph);
  ASSERT_FALSE(first.normals.empty());
  EXPECT_EQ(first.report.value("shares_computed", -1), 4);
  const int tiles = first.report.value("tiles", 0);
  EXPECT_EQ(first.report.value("tiles_computed", -1), tiles);

  // Each edit computes one share and the tiles that share reaches (the
  // cheeks, on both sides of the face, reach nearly every tile at this size;
  // the other regions about half). Each result is checked against a cook
  // keeping no partial results (the one-shot path); the last also against a
  // cook from nothing that keeps them.
  int recomputedInAll = 0;
  for (const std::string region : {"forehead", "nose", "cheek", "chin"}) {
    SCOPED_TRACE(region);
    graph.setParam("grow_" + region, "seed", ParamValue(std::int64_t(900)));
    const SplineCook edited = cookSpline(incremental, graph);
    EXPECT_EQ(edited.report.value("shares_computed", -1), 1) << "only the edited region's share";
    const int recomputed = edited.report.value("tiles_computed", -1);
    std::printf("edit to %s: %d of %d tiles computed again\n", region.c_str(), recomputed, tiles);
    EXPECT_GT(recomputed, 0);
    if (region != "cheek") {
      EXPECT_LT(recomputed, tiles) << "tiles the region does not reach are kept";
    }
    recomputedInAll += recomputed;
    EXPECT_FALSE(identical(edited.normals, first.normals));

    MemoryCache none(0);
    Evaluator oneShot(none);
    EXPECT_TRUE(identical(edited.normals, cookSpline(oneShot, graph).normals)) << "incremental equals a one-shot full cook";
    if (region == "chin") {
      MemoryCache fresh(4ull << 30);
      Evaluator fromNothing(fresh);
      EXPECT_TRUE(identical(edited.normals, cookSpline(fromNothing, graph).normals)) << "and a full cook keeping partial results";
    }
  }
  EXPECT_LT(recomputedInAll, 3 * tiles) << "four edits cost less than three full splines";
}
