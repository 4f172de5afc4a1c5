// Renaming a node: links in and out follow (keys kept), parameters and
// position stay, a preset's exposed targets and named outputs and inputs
// follow, the content hash is unchanged (cached results stay valid), and a
// bad or taken id is refused with the graph untouched.
#include <gtest/gtest.h>

#include "graph_runtime/Preset.h"
#include "graph_runtime/RenameNode.h"
#include "graph_runtime/Runtime.h"
#include "support/TestNodes.h"

using namespace skg;

namespace {

NodeRegistry& registry() {
  static NodeRegistry r = [] {
    NodeRegistry reg;
    NodeTypeInfo src;
    src.name = "Src";
    src.outputs = {{"out", ValueType::Image, ""}};
    src.params = {ParamSpec::integer("seed", 1, 0, 100, "")};
    src.kernel = std::make_shared<FunctionKernel>([](ComputeContext&) {});
    reg.add(src);
    NodeTypeInfo mid = src;
    mid.name = "Mid";
    mid.inputs = {{"in", {ValueType::Image}, true, false, ""}};
    reg.add(mid);
    NodeTypeInfo many = src;
    many.name = "Many";
    many.inputs = {{"parts", {ValueType::Image}, true, true, ""}};
    reg.add(many);
    return reg;
  }();
  return r;
}

Graph sample() {
  Graph g(registry());
  g.addNode("Src", "a");
  g.addNode("Mid", "b");
  g.addNode("Many", "c");
  g.setParam("b", "seed", ParamValue(std::int64_t(7)));
  g.setUi("b", {{"x", 120.0}, {"y", 40.0}});
  g.connect("a", "out", "b", "in");
  g.connect("b", "out", "c", "parts", "forehead");
  g.connect("a", "out", "c", "parts", "nose");
  g.metadata["exposed"] = nlohmann::json::array({{{"name", "seed"}, {"targets", {"b.seed", "a.seed"}}}});
  g.metadata["outputs"] = nlohmann::json::array({{{"name", "normals"}, {"from", "b.out"}}});
  g.metadata["inputs"] = nlohmann::json::array({{{"name", "photos"}, {"to", "b.in"}}});
  return g;
}

}  // namespace

TEST(RenameNode, LinksParametersPositionAndPresetMetadataFollow) {
  Graph g = sample();
  MemoryCache mem(1 << 20);
  const Hash128 before = Evaluator(mem).hashOf(g, "c");
  renameNode(g, "b", "hero-b_2");
  EXPECT_FALSE(g.hasNode("b"));
  const GraphNode& n = g.node("hero-b_2");
  EXPECT_EQ(n.params.getInt("seed"), 7);
  EXPECT_DOUBLE_EQ(n.ui["x"].get<double>(), 120.0);
  ASSERT_EQ(n.inputs.size(), 1u);
  EXPECT_EQ(n.inputs[0].fromNode, "a");
  bool foundKeyed = false;
  for (const Link& l : g.node("c").inputs)
    if (l.fromNode == "hero-b_2") foundKeyed = l.key == "forehead";
  EXPECT_TRUE(foundKeyed) << "the multi-input entry keeps its key";
  EXPECT_EQ(g.metadata["exposed"][0]["targets"], nlohmann::json({"hero-b_2.seed", "a.seed"}));
  EXPECT_EQ(g.metadata["outputs"][0]["from"], "hero-b_2.out");
  EXPECT_EQ(g.metadata["inputs"][0]["to"], "hero-b_2.in");
  EXPECT_NO_THROW(presetInfo(g, "renamed")) << "the metadata still checks against the graph";
  EXPECT_EQ(Evaluator(mem).hashOf(g, "c"), before) << "ids are not content: cached results stay valid";
  // And back.
  renameNode(g, "hero-b_2", "b");
  EXPECT_EQ(g.metadata["outputs"][0]["from"], "b.out");
}

TEST(RenameNode, ABadOrTakenIdIsRefusedWithTheGraphUntouched) {
  Graph g = sample();
  const auto nodes = g.nodes().size();
  EXPECT_THROW(renameNode(g, "b", "a"), GraphError);
  EXPECT_THROW(renameNode(g, "b", "has space"), GraphError);
  EXPECT_THROW(renameNode(g, "b", ""), GraphError);
  EXPECT_THROW(renameNode(g, "nobody", "x"), GraphError);
  EXPECT_TRUE(g.hasNode("b"));
  EXPECT_EQ(g.nodes().size(), nodes);
  EXPECT_EQ(g.node("b").inputs.size(), 1u);
  EXPECT_NO_THROW(renameNode(g, "b", "b")) << "the same id: nothing to do";
}
