#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "graph_runtime/GraphFragment.h"
#include "graph_runtime/RenameNode.h"
#include "graph_runtime/Runtime.h"
#include "support/TestNodes.h"

using namespace skg;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

// src (2) -> a (x gain) -> b (x gain); "strength" drives both gains (max 10).
json gainPresetJson(int revision = 1) {
  json doc = json::parse(R"({"format":"skingraph","version":2,
    "metadata":{"name":"gain","exposed":[{"name":"strength","label":"Strength","targets":["a.gain","b.gain"],"max":10,"doc":"both gains"}],
                "outputs":[{"name":"result","from":"b.out"}],"inputs":[{"name":"source","to":"a.in"}]},
    "nodes":[{"id":"src","type":"Constant","params":{"value":2}},{"id":"a","type":"Scale"},{"id":"b","type":"Scale"},
             {"id":"save","type":"Sink","params":{"path":"never.txt"}}],
    "links":[{"from":"src.out","to":"a.in"},{"from":"a.out","to":"b.in"},{"from":"b.out","to":"save.in"}]})");
  doc["metadata"]["revision"] = revision;
  return doc;
}

GraphInstancePtr gainInstance(const NodeRegistry& r, int revision = 1) {
  return makeGraphInstance(graphFromJson(gainPresetJson(revision), r, "gain.json"), "gain", revision, "h", "gain.json");
}

float pixel(Evaluator& ev, const Graph& g, const std::string& node, const std::string& port) {
  return std::static_pointer_cast<const ImageValue>(pullOutput(ev, g, node, port))->image().at<float>(0, 0);
}

struct Fixture : ::testing::Test {
  void SetUp() override {
    test::registerTestNodes(registry);
    test::computeLog().clear();
  }
  NodeRegistry registry;
  MemoryCache cache{1 << 22};
};

using GraphInstanceTest = Fixture;

}  // namespace

TEST_F(GraphInstanceTest, ItsPortsAreThePresetsNamedInputsAndOutputsAndItsParametersTheExposedOnes) {
  const GraphInstancePtr inst = gainInstance(registry);
  const NodeTypeInfo& t = inst->type;
  ASSERT_EQ(t.inputs.size(), 1u);
  EXPECT_EQ(t.inputs[0].name, "source");
  EXPECT_EQ(t.inputs[0].accepts, std::vector<ValueType>{ValueType::Image});
  ASSERT_EQ(t.outputs.size(), 1u);
  EXPECT_EQ(t.outputs[0].name, "result");
  EXPECT_EQ(t.outputs[0].type, ValueType::Image);
  ASSERT_EQ(t.params.size(), 1u);
  EXPECT_EQ(t.params[0].name, "strength");
  EXPECT_EQ(t.params[0].label, "Strength");
  EXPECT_EQ(t.params[0].doc, "both gains");
  ASSERT_TRUE(t.params[0].max);
  EXPECT_EQ(*t.params[0].max, 10.0) << "the preset's range, narrower than Scale's";
  Graph host(registry);
  const std::string id = host.addInstance(inst);
  EXPECT_EQ(id, "gain1");
  EXPECT_THROW(host.setParamText(id, "strength", "20"), ParamError);
  EXPECT_THROW(host.setParamText(id, "gain", "2"), ParamError) << "only exposed parameters are the instance's";
}

TEST_F(GraphInstanceTest, CooksAsItsContentsWouldWithTheHostFeedingItsInputAndItsSinksUncooked) {
  Graph host(registry);
  host.addInstance(gainInstance(registry), "g");
  host.setParamText("g", "strength", "3");
  EXPECT_FALSE(host.node("g").type->inputs[0].required) << "the contents feed it themselves";
  EXPECT_TRUE(host.validate().empty());
  Evaluator ev(cache);
  EXPECT_FLOAT_EQ(pixel(ev, host, "g", "result"), 2.0f * 3 * 3) << "unlinked, the input keeps the contents' own source";
  host.addNode("Constant", "five");
  host.setParamText("five", "value", "5");
  host.connect("five.out", "g.source");
  EXPECT_FLOAT_EQ(pixel(ev, host, "g", "result"), 5.0f * 3 * 3);
  EXPECT_EQ(test::computeLog().count("g/save"), 0) << "an instance gives its outputs; its contents' sinks write nothing";
  EXPECT_FALSE(fs::exists("never.txt"));
}

TEST_F(GraphInstanceTest, TwoInstancesShareCacheEntriesAndAnEditRecomputesOnlyWhatDependsOnIt) {
  Graph host(registry);
  host.addInstance(gainInstance(registry), "left");
  host.addInstance(gainInstance(registry), "right");
  host.addNode("Collect", "collect");
  host.connect("left.result", "collect.items", "l");
  host.connect("right.result", "collect.items", "r");
  Evaluator ev(cache);
  EXPECT_FLOAT_EQ(pixel(ev, host, "collect", "out"), 2.0f + 20.0f);
  EXPECT_EQ(test::computeLog().count("left/a") + test::computeLog().count("right/a"), 1)
      << "equal contents, parameters and inputs: one computation for both instances";
  test::computeLog().clear();
  host.setParamText("right", "strength", "2");
  EXPECT_FLOAT_EQ(pixel(ev, host, "collect", "out"), 2.0f + 10.0f * 8.0f);
  EXPECT_EQ(test::computeLog().count("right/a"), 1);
  EXPECT_EQ(test::computeLog().count("right/b"), 1);
  EXPECT_EQ(test::computeLog().count("right/src"), 0) << "the source does not depend on the edit: a cache hit";
  EXPECT_EQ(test::computeLog().count("left/a") + test::computeLog().count("left/b"), 0);
  // A third instance set as the right one is now: everything from the cache.
  test::computeLog().clear();
  Graph other(registry);
  other.addInstance(gainInstance(registry), "third");
  other.setParamText("third", "strength", "2");
  EXPECT_FLOAT_EQ(pixel(ev, other, "third", "result"), 8.0f);
  EXPECT_EQ(test::computeLog().total(), 0) << "hashed by contents, not by id or graph";
}

TEST_F(GraphInstanceTest, AGraphFileKeepsTheInstanceWithItsContentsRevisionAndValues) {
  Graph host(registry);
  host.addInstance(gainInstance(registry, 4), "g");
  host.setParamText("g", "strength", "3");
  host.setUi("g", {{"x", 10}, {"y", 20}});
  const json doc = graphToJson(host);
  EXPECT_EQ(doc["version"], kGraphFormatVersion);
  const json& node = doc["nodes"][0];
  EXPECT_FALSE(node.contains("type"));
  EXPECT_EQ(node["instance"]["preset"], "gain");
  EXPECT_EQ(node["instance"]["revision"], 4);
  EXPECT_EQ(node["instance"]["graph"]["nodes"].size(), 4u);
  const Graph back = graphFromJson(doc, registry, "host.json");
  ASSERT_TRUE(back.node("g").instance);
  EXPECT_EQ(back.node("g").instance->revision, 4);
  EXPECT_EQ(back.node("g").params.getFloat("strength"), 3.0);
  EXPECT_EQ(back.node("g").ui["x"], 10);
  Evaluator ev(cache);
  EXPECT_EQ(ev.hashOf(back, "g"), ev.hashOf(host, "g"));
  EXPECT_EQ(graphToJson(back), doc) << "read and written again, byte for byte the same document";
}

TEST_F(GraphInstanceTest, BadInstanceEntriesAreRefusedNamingTheNodeAndField) {
  auto load = [&](const json& instance) {
    const json doc = {{"format", "skingraph"}, {"version", 3}, {"nodes", {{{"id", "g"}, {"instance", instance}}}}};
    try {
      graphFromJson(doc, registry, "host.json");
    } catch (const GraphError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(load(42).find("host.json: node 'g' (/nodes/0/instance): \"instance\" must be an object"), std::string::npos) << load(42);
  EXPECT_NE(load({{"graph", gainPresetJson()}}).find("host.json: node 'g' (/nodes/0/instance/preset): \"preset\" must be a string"), std::string::npos)
      << load({{"graph", gainPresetJson()}});
  EXPECT_NE(load({{"preset", "gain"}}).find("contents (\"graph\", a graph document) are missing"), std::string::npos);
  EXPECT_NE(load({{"preset", "gain"}, {"revision", "two"}, {"graph", gainPresetJson()}}).find("\"revision\" must be an integer"),
            std::string::npos);
  json noOutputs = gainPresetJson();
  noOutputs["metadata"].erase("outputs");
  EXPECT_NE(load({{"preset", "gain"}, {"graph", noOutputs}}).find("names at least one output"), std::string::npos);
  json badInner = gainPresetJson();
  badInner["nodes"][1]["type"] = "Nope";
  EXPECT_NE(load({{"preset", "gain"}, {"graph", badInner}}).find("(/nodes/0/instance/graph): node 'a' (/nodes/1/type): unknown node type 'Nope'"),
            std::string::npos)
      << load({{"preset", "gain"}, {"graph", badInner}});
  // Nine levels of instances in instances: refused, never recursed without bound.
  json deep = gainPresetJson();
  for (int level = 0; level < kMaxInstanceDepth + 1; ++level) {
    json wrapper = gainPresetJson();
    wrapper["nodes"][1] = {{"id", "a"}, {"instance", {{"preset", "gain"}, {"graph", deep}}}};
    wrapper["links"] = {{{"from", "src.out"}, {"to", "a.source"}}, {{"from", "a.result"}, {"to", "b.in"}}, {{"from", "b.out"}, {"to", "save.in"}}};
    wrapper["metadata"]["exposed"][0]["targets"] = {"b.gain"};
    wrapper["metadata"]["inputs"][0]["to"] = "a.source";
    deep = wrapper;
  }
  EXPECT_NE(load({{"preset", "gain"}, {"graph", deep}}).find("nested more than 8 levels deep"), std::string::npos);
}

TEST_F(GraphInstanceTest, InstancesNestAndCookThroughEveryLevel) {
  // outer: its own Scale after an inner gain instance.
  json outer = gainPresetJson();
  outer["nodes"][1] = {{"id", "a"}, {"instance", {{"preset", "gain"}, {"graph", gainPresetJson()}}}, {"params", {{"strength", 3}}}};
  outer["links"] = {{{"from", "src.out"}, {"to", "a.source"}}, {{"from", "a.result"}, {"to", "b.in"}}, {{"from", "b.out"}, {"to", "save.in"}}};
  outer["metadata"]["exposed"][0]["targets"] = {"b.gain"};
  outer["metadata"]["inputs"][0]["to"] = "a.source";
  const GraphInstancePtr inst = makeGraphInstance(graphFromJson(outer, registry, "outer.json"), "outer", 1, "", "outer.json");
  Graph host(registry);
  host.addInstance(inst, "o");
  host.setParamText("o", "strength", "2");
  Evaluator ev(cache);
  EXPECT_FLOAT_EQ(pixel(ev, host, "o", "result"), 2.0f * 9 * 2);
  EXPECT_EQ(test::computeLog().count("o/a/b"), 1) << "inner ids name the path through the instances";
  ASSERT_NE(findNodeDeep(host, "o/a/b"), nullptr);
  EXPECT_EQ(findNodeDeep(host, "o/a/b")->type->name, "Scale");
  EXPECT_EQ(findNodeDeep(host, "o/zz"), nullptr);
}

TEST_F(GraphInstanceTest, RenameCopyAndBypassKeepItAnInstance) {
  Graph host(registry);
  host.addInstance(gainInstance(registry), "g");
  host.setParamText("g", "strength", "3");
  renameNode(host, "g", "renamed");
  ASSERT_TRUE(host.node("renamed").instance);
  EXPECT_EQ(host.node("renamed").params.getFloat("strength"), 3.0);
  const Graph fragment = extractFragment(host, {"renamed"});
  addFragment(host, fragment, false, 10, 10);
  ASSERT_TRUE(host.hasNode("renamed_2"));
  EXPECT_TRUE(host.node("renamed_2").instance);
  host.addNode("Constant", "five");
  host.setParamText("five", "value", "5");
  host.connect("five.out", "renamed.source");
  host.setBypassed("renamed", true);
  Evaluator ev(cache);
  EXPECT_FLOAT_EQ(pixel(ev, host, "renamed", "result"), 5.0f) << "bypassed, the instance passes its input through";
}

TEST_F(GraphInstanceTest, AnUpdateKeepsTheValuesAndLinksThatStillFitAndSaysWhatItDropped) {
  Graph host(registry);
  host.addInstance(gainInstance(registry, 1), "g");
  host.setParamText("g", "strength", "3");
  host.addNode("Constant", "five");
  host.connect("five.out", "g.source");
  host.addNode("Scale", "after");
  host.connect("g.result", "after.in");
  // Revision 2 renames its output and adds a parameter.
  json v2 = gainPresetJson(2);
  v2["metadata"]["outputs"][0]["name"] = "scaled";
  v2["metadata"]["exposed"].push_back({{"name", "base"}, {"targets", {"src.value"}}});
  const GraphInstancePtr updated = makeGraphInstance(graphFromJson(v2, registry, "gain.json"), "gain", 2, "h2", "gain.json");
  const std::vector<std::string> lost = replaceInstance(host, "g", updated);
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_NE(lost[0].find("link g.result -> after.in dropped"), std::string::npos) << lost[0];
  EXPECT_EQ(host.node("g").instance->revision, 2);
  EXPECT_EQ(host.node("g").params.getFloat("strength"), 3.0);
  EXPECT_EQ(host.node("g").params.getFloat("base"), 2.0) << "a new parameter starts at the preset's value";
  ASSERT_EQ(host.node("g").inputs.size(), 1u);
  EXPECT_EQ(host.node("g").inputs[0].fromNode, "five");
}

TEST_F(GraphInstanceTest, APresetFileBecomesAnInstanceWithItsRevisionAndAHashThatTellsAnUpdateApart) {
  const fs::path dir = fs::temp_directory_path() / ("skg_instance_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "gain.json";
  std::ofstream(file) << gainPresetJson(3).dump(2);
  const GraphInstancePtr placed = instanceFromFile(file, registry, dir);
  EXPECT_EQ(placed->preset, "gain");
  EXPECT_EQ(placed->revision, 3);
  EXPECT_EQ(placed->sourceHash, contentHashOf(loadGraph(file, registry)));
  json changed = gainPresetJson(3);
  changed["nodes"][0]["params"]["value"] = 4;
  std::ofstream(file) << changed.dump(2);
  EXPECT_NE(placed->sourceHash, contentHashOf(loadGraph(file, registry)));
  json badRevision = gainPresetJson();
  badRevision["metadata"]["revision"] = 0;
  std::ofstream(file) << badRevision.dump(2);
  EXPECT_THROW(instanceFromFile(file, registry, dir), GraphError);
  fs::remove_all(dir);
}
