#include <gtest/gtest.h>

#include "graph_runtime/Runtime.h"
#include "support/TestNodes.h"

using namespace skg;

namespace {

struct GraphTest : ::testing::Test {
  GraphTest() { test::registerTestNodes(registry); }
  NodeRegistry registry;
};

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const GraphError& e) {
    return e.what();
  }
  return {};
}

struct RecordingObserver : GraphObserver {
  std::vector<std::set<std::string>> dirtiedSets;
  int params = 0, added = 0, removed = 0, links = 0;
  void dirtied(const std::set<std::string>& ids) override { dirtiedSets.push_back(ids); }
  void paramChanged(const std::string&, const std::string&) override { ++params; }
  void nodeAdded(const std::string&) override { ++added; }
  void nodeRemoved(const std::string&) override { ++removed; }
  void linkAdded(const Link&) override { ++links; }
};

}  // namespace

TEST_F(GraphTest, IncompatibleTypesAreRefusedNamingBothPortsAndTypes) {
  Graph g(registry);
  g.addNode("MakeNormals", "n");
  g.addNode("Scale", "s");
  const std::string why = errorOf([&] { g.connect("n.out", "s.in"); });
  EXPECT_NE(why.find("'n.out' (NormalMap)"), std::string::npos) << why;
  EXPECT_NE(why.find("'s.in' (Image)"), std::string::npos) << why;
  EXPECT_TRUE(g.links().empty());
  EXPECT_EQ(g.checkConnect("n", "out", "s", "in"), why);
}

TEST_F(GraphTest, CyclesAreRefused) {
  Graph g(registry);
  g.addNode("Constant", "c");
  g.addNode("Scale", "a");
  g.addNode("Scale", "b");
  g.connect("c.out", "a.in");
  g.connect("a.out", "b.in");
  EXPECT_NE(errorOf([&] { g.connect("b.out", "a.in"); }).find("cycle"), std::string::npos);
  EXPECT_NE(errorOf([&] { g.connect("a.out", "a.in"); }).find("cycle"), std::string::npos);
  // The refused edit left the graph unchanged.
  EXPECT_EQ(g.node("a").inputs.at(0).fromNode, "c");
}

TEST_F(GraphTest, UnknownTypesNodesPortsAndParameters) {
  Graph g(registry);
  EXPECT_NE(errorOf([&] { g.addNode("Teleport"); }).find("unknown node type 'Teleport'"), std::string::npos);
  g.addNode("Constant", "c");
  g.addNode("Scale", "s");
  EXPECT_NE(errorOf([&] { g.connect("c.nope", "s.in"); }).find("no output 'nope'"), std::string::npos);
  EXPECT_NE(errorOf([&] { g.connect("c.out", "s.nope"); }).find("no input 'nope'"), std::string::npos);
  EXPECT_NE(errorOf([&] { g.connect("ghost.out", "s.in"); }).find("no node 'ghost'"), std::string::npos);
  const std::string why = errorOf([&] { g.setParamJson("s", "factor", 2.0); });
  EXPECT_NE(why.find("no parameter 'factor'"), std::string::npos) << why;
  EXPECT_NE(why.find("gain"), std::string::npos) << "the message lists the known parameters: " << why;
  EXPECT_NE(errorOf([&] { g.addNode("Constant", "c"); }).find("already exists"), std::string::npos);
  EXPECT_NE(errorOf([&] { g.addNode("Constant", "bad.id"); }).find("not a valid node id"), std::string::npos);
}

TEST_F(GraphTest, ParameterValuesAreValidatedAndNamed) {
  Graph g(registry);
  g.addNode("Scale", "s");
  const std::string range = errorOf([&] { g.setParamJson("s", "gain", 1000.0); });
  EXPECT_NE(range.find("node 's' parameter 'gain'"), std::string::npos) << range;
  EXPECT_NE(range.find("maximum 100"), std::string::npos) << range;
  EXPECT_NE(errorOf([&] { g.setParamJson("s", "gain", "big"); }).find("expected a number"), std::string::npos);
  EXPECT_NE(errorOf([&] { g.setParam("s", "gain", ParamValue(true)); }), "");
  EXPECT_EQ(g.node("s").params.getFloat("gain"), 1.0) << "a refused value leaves the old one";
  g.setParamText("s", "gain", "2.5");
  EXPECT_EQ(g.node("s").params.getFloat("gain"), 2.5);
  g.resetParam("s", "gain");
  EXPECT_EQ(g.node("s").params.getFloat("gain"), 1.0);
}

TEST_F(GraphTest, MissingRequiredInputsAreReportedPerNode) {
  Graph g(registry);
  g.addNode("Constant", "c");
  g.addNode("Add", "sum");
  g.connect("c.out", "sum.a");
  const auto problems = g.validate();
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("node 'sum'"), std::string::npos);
  EXPECT_NE(problems[0].find("'b'"), std::string::npos);
}

TEST_F(GraphTest, SingleInputsRelinkAndMultiInputsKeyEntries) {
  Graph g(registry);
  g.addNode("Constant", "c1");
  g.addNode("Constant", "c2");
  g.addNode("Scale", "s");
  g.connect("c1.out", "s.in");
  g.connect("c2.out", "s.in");
  ASSERT_EQ(g.node("s").inputs.size(), 1u);
  EXPECT_EQ(g.node("s").inputs[0].fromNode, "c2");

  g.addNode("Collect", "col");
  g.connect("c1.out", "col.items", "forehead");
  g.connect("c2.out", "col.items", "nose");
  EXPECT_EQ(g.node("col").inputs.size(), 2u);
  EXPECT_NE(errorOf([&] { g.connect("s.out", "col.items", "nose"); }).find("already has an entry 'nose'"), std::string::npos);
  EXPECT_NE(errorOf([&] { g.connect("c1.out", "s.in", "k"); }).find("only for multi-inputs"), std::string::npos);
  g.disconnect("col", "items", "nose");
  EXPECT_EQ(g.node("col").inputs.size(), 1u);
}

TEST_F(GraphTest, EditsNotifyObserversWithTheDownstreamClosure) {
  Graph g(registry);
  RecordingObserver obs;
  g.addObserver(&obs);
  g.addNode("Constant", "c");
  g.addNode("Scale", "a");
  g.addNode("Scale", "b");
  g.addNode("Constant", "other");
  g.connect("c.out", "a.in");
  g.connect("a.out", "b.in");
  obs.dirtiedSets.clear();
  g.setParamJson("a", "gain", 3.0);
  ASSERT_EQ(obs.dirtiedSets.size(), 1u);
  EXPECT_EQ(obs.dirtiedSets[0], (std::set<std::string>{"a", "b"}));
  g.setParamJson("a", "gain", 3.0);  // no change, no notification
  EXPECT_EQ(obs.dirtiedSets.size(), 1u);
  EXPECT_EQ(obs.params, 1);
  g.removeNode("a");
  EXPECT_EQ(obs.removed, 1);
  EXPECT_TRUE(g.node("b").inputs.empty());
  EXPECT_EQ(obs.dirtiedSets.back(), (std::set<std::string>{"b"}));
  Graph copy = g;  // snapshots carry no observers
  copy.setParamJson("b", "gain", 5.0);
  EXPECT_EQ(obs.params, 1);
  g.removeObserver(&obs);
}

TEST_F(GraphTest, RenameKeepsLinks) {
  Graph g(registry);
  g.addNode("Constant", "c");
  g.addNode("Scale", "a");
  g.addNode("Collect", "col");
  g.connect("c.out", "a.in");
  g.connect("a.out", "col.items");
  g.renameNode("a", "gain_stage");
  EXPECT_FALSE(g.hasNode("a"));
  ASSERT_EQ(g.node("gain_stage").inputs.size(), 1u);
  EXPECT_EQ(g.node("col").inputs.at(0).fromNode, "gain_stage");
  EXPECT_EQ(g.node("col").inputs.at(0).key, "gain_stage");
}

TEST_F(GraphTest, RegistryDescribesTypesAsJson) {
  const auto doc = registry.describe();
  bool found = false;
  for (const auto& t : doc["types"]) {
    if (t["name"] != "Scale") continue;
    found = true;
    EXPECT_EQ(t["version"], 2);
    EXPECT_EQ(t["inputs"][0]["types"][0], "Image");
    EXPECT_EQ(t["params"][0]["name"], "gain");
    EXPECT_EQ(t["params"][0]["max"], 100.0);
  }
  EXPECT_TRUE(found);
}

TEST_F(GraphTest, RegistryRefusesBrokenDeclarations) {
  NodeTypeInfo t;
  t.name = "Broken";
  t.kernel = std::make_shared<FunctionKernel>([](ComputeContext&) {});
  t.params = {ParamSpec::real("x", 5.0, 0.0, 1.0, "default outside its own range")};
  EXPECT_THROW(registry.add(t), std::logic_error);
  NodeTypeInfo dup;
  dup.name = "Constant";
  dup.kernel = t.kernel;
  EXPECT_THROW(registry.add(dup), std::logic_error);
}

TEST_F(GraphTest, UpstreamAndDownstreamFollowLinks) {
  Graph g(registry);
  g.addNode("Constant", "c");
  g.addNode("Scale", "a");
  g.addNode("Scale", "b");
  g.addNode("Constant", "lone");
  g.connect("c.out", "a.in");
  g.connect("a.out", "b.in");
  EXPECT_EQ(g.upstream({"b"}), (std::set<std::string>{"a", "b", "c"}));
  EXPECT_EQ(g.upstream({"a", "lone", "missing"}), (std::set<std::string>{"a", "c", "lone"}));
  EXPECT_EQ(g.downstream("a"), (std::set<std::string>{"a", "b"}));
}
