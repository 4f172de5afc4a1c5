// How a cook is split into farm jobs (app/dispatch/FarmPlan.h), on the
// default full-face graph, whose structure is known: four regions grown from
// shared prep nodes, one spline, two renders, twenty sinks.
#include <algorithm>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "BuiltinNodes.h"
#include "FarmPlan.h"
#include "graph_runtime/Runtime.h"

using namespace skg;

namespace {

struct FullFace : ::testing::Test {
  void SetUp() override {
    registerBuiltinNodes(registry);
    graph.emplace(loadGraph(SKINGRAPH_PRESETS "/full_face.json", registry));
  }
  std::map<std::string, const FarmJob*> byName(const FarmPlan& plan) {
    std::map<std::string, const FarmJob*> m;
    for (const FarmJob& j : plan.jobs) m[j.name] = &j;
    return m;
  }
  std::vector<std::string> afterNames(const FarmPlan& plan, const FarmJob& job) {
    std::vector<std::string> names;
    for (int a : job.after) names.push_back(plan.jobs[a].name);
    std::sort(names.begin(), names.end());
    return names;
  }
  NodeRegistry registry;
  std::optional<Graph> graph;
};

}  // namespace

TEST_F(FullFace, EachExpensiveNodeIsAJobAfterThePrepJobAndTheSinksComeLast) {
  const FarmPlan plan = planFarmCook(*graph, graph->sinks());
  auto jobs = byName(plan);
  ASSERT_EQ(plan.jobs.size(), 9u);  // prep, 4 grows, spline, 2 renders, sinks
  for (const char* name : {"prep", "grow_forehead", "grow_nose", "grow_cheek", "grow_chin", "spline", "render", "render_flat", "sinks"})
    ASSERT_TRUE(jobs.count(name)) << name;
  EXPECT_EQ(plan.jobs.front().name, "prep");
  EXPECT_EQ(plan.jobs.back().name, "sinks");
  // Every job comes after those it waits for: submission order is valid.
  for (std::size_t j = 0; j < plan.jobs.size(); ++j)
    for (int a : plan.jobs[j].after) EXPECT_LT(a, static_cast<int>(j)) << plan.jobs[j].name;
  EXPECT_EQ(afterNames(plan, *jobs["grow_nose"]), std::vector<std::string>{"prep"});
  EXPECT_EQ(afterNames(plan, *jobs["spline"]),
            (std::vector<std::string>{"grow_cheek", "grow_chin", "grow_forehead", "grow_nose", "prep"}));
  const auto& renderAfter = afterNames(plan, *jobs["render"]);
  EXPECT_TRUE(std::count(renderAfter.begin(), renderAfter.end(), "spline")) << "the render shows the spliced map";
  // The prep job computes what the grows read, and nothing below an expensive node.
  const auto& prep = jobs["prep"]->targets;
  for (const char* t : {"select_nose", "flatten_nose", "regions"}) EXPECT_TRUE(std::count(prep.begin(), prep.end(), t)) << t;
  for (const char* t : {"height", "bake_mikktspace", "grow_nose"}) EXPECT_FALSE(std::count(prep.begin(), prep.end(), t)) << t;
  EXPECT_EQ(jobs["sinks"]->targets.size(), graph->sinks().size());
  for (const FarmJob& j : plan.jobs) EXPECT_FALSE(j.perVariant);
}

TEST_F(FullFace, AWedgeSharesEverythingItsParameterDoesNotReach) {
  const std::vector<WedgeVariant> variants = wedgeVariants({parseWedge("grow_nose.seed=1,2,3,4")});
  ASSERT_EQ(variants.size(), 4u);
  EXPECT_EQ(variants[2].name, "grow_nose.seed-3");
  const FarmPlan plan = planWedge(*graph, graph->sinks(), {"grow_nose"}, variants);
  ASSERT_EQ(plan.jobs.size(), 2u);
  EXPECT_EQ(plan.jobs[0].name, "common");
  const auto& common = plan.jobs[0].targets;
  // The other regions' growth is shared; the nose's growth and the spline vary.
  for (const char* t : {"grow_forehead", "grow_cheek", "grow_chin", "select_nose", "flatten_nose"})
    EXPECT_TRUE(std::count(common.begin(), common.end(), t)) << t;
  for (const char* t : {"grow_nose", "spline", "render"}) EXPECT_FALSE(std::count(common.begin(), common.end(), t)) << t;
  EXPECT_TRUE(plan.jobs[1].perVariant);
  EXPECT_EQ(plan.jobs[1].after, std::vector<int>{0});
  EXPECT_EQ(plan.variants.size(), 4u);
}

TEST(FarmPlan, WedgeAxesMakeACrossProductAndBadOnesAreRefused) {
  const auto v = wedgeVariants({parseWedge("a.seed=1,2"), parseWedge("strength=0.5,1,2")});
  ASSERT_EQ(v.size(), 6u);
  EXPECT_EQ(v[0].name, "a.seed-1_strength-0.5");
  EXPECT_EQ(v[5].name, "a.seed-2_strength-2");
  ASSERT_EQ(v[4].overrides.size(), 2u);
  EXPECT_EQ(v[4].overrides[0].node, "a");
  EXPECT_EQ(v[4].overrides[0].text, "2");
  EXPECT_EQ(v[4].overrides[1].node, "");
  EXPECT_EQ(v[4].overrides[1].param, "strength");
  EXPECT_EQ(v[4].overrides[1].text, "1");
  EXPECT_EQ(safeName("out/../x y"), "out_.._x_y");
  for (const char* bad : {"seed", "=1,2", "a.seed=", "a.=1", "a.seed=1,,2"}) EXPECT_THROW(parseWedge(bad), std::invalid_argument) << bad;
  std::vector<WedgeAxis> huge(5, parseWedge("a.seed=1,2,3,4,5,6,7,8,9,10"));
  EXPECT_THROW(wedgeVariants(huge), std::invalid_argument) << "100,000 variants";
}

TEST(FarmPlan, AGraphInstanceHoldingAnExpensiveNodeIsAJobOfItsOwn) {
  NodeRegistry registry;
  registerBuiltinNodes(registry);
  const Graph g = loadGraph(SKINGRAPH_PRESETS "/../docs/graphs/region_instances.json", registry);
  const FarmPlan plan = planFarmCook(g, g.sinks());
  std::set<std::string> names;
  for (const FarmJob& j : plan.jobs) names.insert(j.name);
  EXPECT_EQ(names, (std::set<std::string>{"forehead1", "nose1", "cheek1", "sinks"})) << "each instance grows a region (Synthesize inside)";
}
