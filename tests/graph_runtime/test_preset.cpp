#include <gtest/gtest.h>

#include "graph_runtime/Runtime.h"
#include "support/TestNodes.h"

using namespace skg;
using nlohmann::json;

namespace {

Graph gainPreset(const NodeRegistry& r) {
  return graphFromJson(json::parse(R"({"format":"skingraph","version":2,
    "metadata":{"exposed":[{"name":"strength","targets":["a.gain","b.gain"],"max":10,"doc":"both gains"}],
                "outputs":[{"name":"result","from":"b.out"}],"inputs":[{"name":"source","to":"a.in"}]},
    "nodes":[{"id":"src","type":"Constant","params":{"value":2}},{"id":"a","type":"Scale"},{"id":"b","type":"Scale"}],
    "links":[{"from":"src.out","to":"a.in"},{"from":"a.out","to":"b.in"}]})"),
                       r, "gain.json");
}

}  // namespace

TEST(Preset, ExposedParametersDriveEveryTargetWithinTheirRange) {
  NodeRegistry r;
  test::registerTestNodes(r);
  Graph g = gainPreset(r);
  const PresetInfo info = presetInfo(g, "gain.json");
  ASSERT_EQ(info.exposed.size(), 1u);
  setExposed(g, info, "strength", "3");
  EXPECT_EQ(g.node("a").params.getFloat("gain"), 3.0);
  EXPECT_EQ(g.node("b").params.getFloat("gain"), 3.0);
  EXPECT_THROW(setExposed(g, info, "strength", "20"), ParamError) << "the preset's max is 10 (the target's is 100)";
  EXPECT_THROW(setExposed(g, info, "power", "1"), ParamError);
}

TEST(Preset, InsertedAsAGroupWithPrefixedIdsAndNamedOutputs) {
  NodeRegistry r;
  test::registerTestNodes(r);
  const Graph preset = gainPreset(r);
  Graph host(r);
  host.addNode("Collect", "collect");
  const auto outputs = insertPreset(host, preset, presetInfo(preset, "gain.json"), "left");
  const auto outputs2 = insertPreset(host, preset, presetInfo(preset, "gain.json"), "right");
  EXPECT_TRUE(host.hasNode("left_src"));
  EXPECT_TRUE(host.hasNode("right_b"));
  ASSERT_EQ(outputs.at("result"), "left_b.out");
  EXPECT_EQ(outputs.at("source"), "left_a.in") << "named inputs say where a host plugs in";
  host.connect(outputs.at("result"), "collect.items", "l");
  host.connect(outputs2.at("result"), "collect.items", "r");
  MemoryCache cache(1 << 20);
  Evaluator ev(cache);
  auto v = std::static_pointer_cast<const ImageValue>(pullOutput(ev, host, "collect", "out"));
  EXPECT_FLOAT_EQ(v->image().at<float>(0, 0), 2.0f + 20.0f) << "key order l, r: weights 1 and 10";
}

TEST(Preset, BadExposedEntriesAreRefusedNamingThem) {
  NodeRegistry r;
  test::registerTestNodes(r);
  Graph g(r);
  g.addNode("Scale", "a");
  g.metadata = {{"exposed", {{{"name", "x"}, {"targets", {"a.factor"}}}}}};
  try {
    presetInfo(g, "p.json");
    FAIL();
  } catch (const GraphError& e) {
    EXPECT_NE(std::string(e.what()).find("'x'): node 'a' has no parameter 'factor'"), std::string::npos) << e.what();
  }
}
