// Bypass: a bypassed node passes its first matching input through, computes
// nothing, reads only what it passes through, and comes back with its
// settings; sinks write nothing; types that cannot pass anything through are
// refused; the flag survives files, copies and renames.
#include <gtest/gtest.h>

#include "graph_runtime/Bypass.h"
#include "graph_runtime/GraphFile.h"
#include "graph_runtime/GraphFragment.h"
#include "graph_runtime/RenameNode.h"
#include "graph_runtime/Runtime.h"
#include "support/TestNodes.h"
#include "support/TestPaths.h"

using namespace skg;
using test::computeLog;

namespace {

struct BypassTest : ::testing::Test {
  BypassTest() : cache(64 << 20), evaluator(cache) {
    test::registerTestNodes(registry);
    computeLog().clear();
  }
  // c (2) -> gain (x3) -> add (+ offset 1, b from d = 10)
  Graph chain() {
    Graph g(registry);
    g.addNode("Constant", "c");
    g.addNode("Constant", "d");
    g.addNode("Scale", "gain");
    g.addNode("Add", "add");
    g.setParamJson("c", "value", 2.0);
    g.setParamJson("d", "value", 10.0);
    g.setParamJson("gain", "gain", 3.0);
    g.setParamJson("add", "offset", 1.0);
    g.connect("c.out", "gain.in");
    g.connect("gain.out", "add.a");
    g.connect("d.out", "add.b");
    return g;
  }
  float value(const Graph& g, const std::string& node) {
    auto v = std::static_pointer_cast<const ImageValue>(pullOutput(evaluator, g, node, "out"));
    return v->image().at<float>(0, 0);
  }
  NodeRegistry registry;
  MemoryCache cache;
  Evaluator evaluator;
};

}  // namespace

TEST_F(BypassTest, TheFirstMatchingInputIsPassedThroughAndNothingIsComputed) {
  EXPECT_EQ(bypassInputs(registry.get("Scale")), std::vector<std::string>{"in"});
  EXPECT_EQ(bypassInputs(registry.get("Add")), std::vector<std::string>{"a"});  // the first Image input
  Graph g = chain();
  EXPECT_FLOAT_EQ(value(g, "add"), 2 * 3 + 10 + 1);
  g.setBypassed("gain", true);
  computeLog().clear();
  EXPECT_FLOAT_EQ(value(g, "add"), 2 + 10 + 1);
  EXPECT_EQ(computeLog().count("gain"), 0);
  EXPECT_EQ(computeLog().count("add"), 1);
  // The value passed through is the input's own (shared, not copied).
  const CookResult r = evaluator.cook(g, {"c", "gain"});
  EXPECT_EQ(r.results.at("gain")->outputs[0].get(), r.results.at("c")->outputs[0].get());
  // Its parameters do nothing while bypassed: editing them recomputes nothing downstream.
  computeLog().clear();
  g.setParamJson("gain", "gain", 7.0);
  EXPECT_FLOAT_EQ(value(g, "add"), 13);
  EXPECT_EQ(computeLog().total(), 0);
  // Back on, with its (edited) settings; the unbypassed result of before is a cache hit.
  g.setBypassed("gain", false);
  EXPECT_FLOAT_EQ(value(g, "add"), 2 * 7 + 10 + 1);
  g.setParamJson("gain", "gain", 3.0);
  computeLog().clear();
  EXPECT_FLOAT_EQ(value(g, "add"), 2 * 3 + 10 + 1);
  EXPECT_EQ(computeLog().total(), 0);
}

TEST_F(BypassTest, OnlyThePassedThroughInputsAreCooked) {
  Graph g = chain();
  g.setBypassed("add", true);
  computeLog().clear();
  EXPECT_FLOAT_EQ(value(g, "add"), 6);
  EXPECT_EQ(computeLog().count("d"), 0) << "add.b is not passed through: d is not needed";
  // A bypassed node needs its passed-through input, and only that.
  g.disconnect("add", "b");
  EXPECT_TRUE(g.validate().empty());
  g.disconnect("add", "a");
  ASSERT_EQ(g.validate().size(), 1u);
  EXPECT_NE(g.validate()[0].find("'a'"), std::string::npos);
  const CookResult r = evaluator.cook(g, {"add"});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.nodes.at("add").message.find("bypassed, but input 'a' (passed through) is not connected"), std::string::npos);
}

TEST_F(BypassTest, TypesWithNothingToPassThroughAreRefusedAndSinksWriteNothing) {
  Graph g(registry);
  g.addNode("Constant", "c");
  try {
    g.setBypassed("c", true);
    FAIL() << "a Constant has no input to pass through";
  } catch (const GraphError& e) {
    EXPECT_NE(std::string(e.what()).find("node 'c': Constant cannot be bypassed: no input carries its output 'out' (Image) to pass through"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(g.node("c").bypassed);
  test::TempDir dir;
  g.addNode("Sink", "save");
  g.setParamJson("save", "path", (dir / "mean.txt").string());
  g.connect("c.out", "save.in");
  g.setBypassed("save", true);
  computeLog().clear();
  const CookResult r = evaluator.cook(g, {"save"});
  EXPECT_TRUE(r.ok);
  EXPECT_FALSE(std::filesystem::exists(dir / "mean.txt"));
  EXPECT_EQ(computeLog().total(), 0) << "nothing upstream of a bypassed sink is cooked";
}

TEST_F(BypassTest, TheFlagSurvivesFilesCopiesAndRenames) {
  Graph g = chain();
  g.setBypassed("gain", true);
  const nlohmann::json doc = graphToJson(g);
  Graph back = graphFromJson(doc, registry, "mem.json");
  EXPECT_TRUE(back.node("gain").bypassed);
  EXPECT_FALSE(back.node("add").bypassed);
  EXPECT_FALSE(graphToJson(back)["nodes"][0].contains("bypass")) << "written only when set";
  nlohmann::json bad = doc;
  for (auto& n : bad["nodes"])
    if (n["id"] == "gain") n["bypass"] = "yes";
  try {
    graphFromJson(bad, registry, "bad.json");
    FAIL();
  } catch (const GraphError& e) {
    EXPECT_NE(std::string(e.what()).find("\"bypass\" must be true or false"), std::string::npos) << e.what();
  }
  const Graph fragment = extractFragment(g, {"gain"});
  EXPECT_TRUE(fragment.node("gain").bypassed);
  renameNode(g, "gain", "booster");
  EXPECT_TRUE(g.node("booster").bypassed);
  EXPECT_FLOAT_EQ(value(g, "add"), 13);
}
