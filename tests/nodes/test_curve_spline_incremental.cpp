// Incremental recompute in space: after an edit to one region's growth,
// CurveSpline computes that region's share and the tiles it reaches only,
// TangentSpaceBake the tiles whose detail changed, and the face map and its
// bake are the same, to the bit, as a cook from nothing, either keeping
// partial results or not (skingraph-cook's one-shot path, which bakes the
// map in one piece).
#include <gtest/gtest.h>

#include "BuiltinNodes.h"
#include "graph_runtime/Proxy.h"
#include "graph_runtime/Runtime.h"
#include "graph_runtime/values/NormalMapValue.h"

using namespace skg;

namespace {

// The face map and its MikkTSpace bake (TangentSpaceBake, tile by tile
// when the face map carries tile keys), with the nodes' reports.
struct SplineCook {
  cv::Mat normals, baked, bakedMask;
  nlohmann::json report, bakeReport;
};

SplineCook cookSpline(Evaluator& evaluator, const Graph& graph) {
  const CookResult r = evaluator.cook(graph, {"spline", "bake_mikktspace"});
  EXPECT_TRUE(r.ok);
  if (!r.ok) return {};
  const auto face = std::static_pointer_cast<const NormalMapValue>(r.results.at("spline")->outputs.at(0));
  const auto baked = std::static_pointer_cast<const NormalMapValue>(r.results.at("bake_mikktspace")->outputs.at(0));
  return {face->normals(), baked->normals(), baked->mask(), r.nodes.at("spline").report, r.nodes.at("bake_mikktspace").report};
}

bool identical(const cv::Mat& a, const cv::Mat& b);

bool sameCook(const SplineCook& a, const SplineCook& b) {
  return identical(a.normals, b.normals) && identical(a.baked, b.baked) && identical(a.bakedMask, b.bakedMask);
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
  EXPECT_EQ(first.bakeReport.value("tiles_computed", -1), tiles) << "TangentSpaceBake works by tile on a face map with tile keys";

  // Each edit computes one share and the tiles that share reaches (the
  // cheeks, on both sides of the face, reach nearly every tile at this size;
  // the other regions about half). Each result is checked against a cook
  // keeping no partial results (the one-shot path); the last also against a
  // cook from nothing that keeps them.
  // The bake's tiles read their neighbours' detail (its padding and bilinear
  // sample reach 19 texels past a tile), so an edit rebakes the changed
  // tiles and the ring around them: at this size most of the map.
  int recomputedInAll = 0, rebakedInAll = 0;
  for (const std::string region : {"forehead", "nose", "cheek", "chin"}) {
    SCOPED_TRACE(region);
    graph.setParam("grow_" + region, "seed", ParamValue(std::int64_t(900)));
    const SplineCook edited = cookSpline(incremental, graph);
    EXPECT_EQ(edited.report.value("shares_computed", -1), 1) << "only the edited region's share";
    const int recomputed = edited.report.value("tiles_computed", -1);
    const int rebaked = edited.bakeReport.value("tiles_computed", -1);
    std::printf("edit to %s: %d of %d spline tiles and %d bake tiles computed again\n", region.c_str(), recomputed, tiles, rebaked);
    EXPECT_GT(rebaked, 0);
    rebakedInAll += rebaked;
    EXPECT_GT(recomputed, 0);
    if (region != "cheek") {
      EXPECT_LT(recomputed, tiles) << "tiles the region does not reach are kept";
    }
    recomputedInAll += recomputed;
    EXPECT_FALSE(identical(edited.normals, first.normals));

    MemoryCache none(0);
    Evaluator oneShot(none);
    EXPECT_TRUE(sameCook(edited, cookSpline(oneShot, graph))) << "incremental equals a one-shot full cook (the bake in one piece)";
    if (region == "chin") {
      MemoryCache fresh(4ull << 30);
      Evaluator fromNothing(fresh);
      EXPECT_TRUE(sameCook(edited, cookSpline(fromNothing, graph))) << "and a full cook keeping partial results";
    }
  }
  EXPECT_LT(recomputedInAll, 3 * tiles) << "four edits cost less than three full splines";
  EXPECT_LT(rebakedInAll, 4 * tiles) << "some edits keep bake tiles";
}
