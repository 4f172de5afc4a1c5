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

TEST(Preset, ExposingAndUnexposingValidateAndKeepTheListReadable) {
  NodeRegistry r;
  test::registerTestNodes(r);
  Graph g(r);
  g.addNode("Constant", "c");
  g.addNode("Scale", "s");
  g.addNode("Scale", "t");
  ExposedParam gain;
  gain.name = "gain";
  gain.label = "Gain";
  gain.targets = {{"s", "gain"}, {"t", "gain"}};
  gain.min = 0.5;
  gain.max = 4.0;
  g.metadata = withExposed(g, gain);
  const PresetInfo info = presetInfo(g, "g");
  ASSERT_EQ(info.exposed.size(), 1u);
  EXPECT_EQ(info.exposed[0].label, "Gain");
  EXPECT_EQ(exposedNameOf(info, "t", "gain"), "gain");
  setExposed(g, info, "gain", "2.5");
  EXPECT_DOUBLE_EQ(g.node("t").params.getFloat("gain"), 2.5);
  auto refused = [&](ExposedParam p, const std::string& why) {
    try {
      withExposed(g, p);
      ADD_FAILURE() << "accepted " << p.name;
    } catch (const GraphError& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  };
  ExposedParam p;
  p.targets = {{"c", "value"}};
  p.name = "2fast";
  refused(p, "letters, digits and '_'");
  p.name = "gain";
  refused(p, "already exposes a parameter of that name");
  p.name = "other";
  p.targets = {{"s", "gain"}};
  refused(p, "s.gain is already exposed as 'gain'");
  p.targets = {{"c", "value"}, {"c", "size"}};
  refused(p, "different types");
  p.targets = {{"c", "value"}};
  p.min = 3.0;
  p.max = 1.0;
  refused(p, "the minimum is above the maximum");
  p.targets = {{"nobody", "value"}};
  refused(p, "no node 'nobody'");
  g.metadata = withoutExposed(g, "gain");
  EXPECT_FALSE(g.metadata.contains("exposed"));
  EXPECT_THROW(withoutExposed(g, "gain"), GraphError);
}

TEST(Preset, RemovingNodesDropsTheirReferencesSoTheGraphStillLoads) {
  const nlohmann::json md = nlohmann::json::parse(R"({"name": "g",
    "exposed": [{"name": "gain", "targets": ["s.gain", "t.gain"]}, {"name": "only_t", "targets": ["t.gain"]}],
    "outputs": [{"name": "out", "from": "t.out"}, {"name": "keep", "from": "s.out"}],
    "inputs": [{"name": "src", "to": "t.in"}]})");
  const nlohmann::json after = metadataWithoutNodes(md, {"t"});
  ASSERT_EQ(after["exposed"].size(), 1u);
  EXPECT_EQ(after["exposed"][0]["targets"], nlohmann::json::array({"s.gain"}));
  EXPECT_EQ(after["outputs"].size(), 1u);
  EXPECT_EQ(after["outputs"][0]["name"], "keep");
  EXPECT_TRUE(after["inputs"].empty());
  EXPECT_EQ(after["name"], "g");
  EXPECT_FALSE(metadataWithoutNodes(md, {"s", "t"}).contains("exposed"));
  EXPECT_EQ(metadataWithoutNodes(md, {"nobody"}), md);
}
