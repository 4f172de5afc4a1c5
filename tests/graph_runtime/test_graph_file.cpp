#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>

#include <gtest/gtest.h>

#include "graph_runtime/Runtime.h"
#include "support/TestNodes.h"
#include "support/TestPaths.h"

using namespace skg;
using nlohmann::json;

namespace {

struct GraphFileTest : ::testing::Test {
  GraphFileTest() { test::registerTestNodes(registry); }
  NodeRegistry registry;
};

std::string loadError(const NodeRegistry& r, const std::filesystem::path& p) {
  try {
    loadGraph(p, r);
  } catch (const GraphError& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST_F(GraphFileTest, RoundTripPreservesEverything) {
  Graph g(registry);
  g.addNode("Constant", "c");
  g.addNode("Scale", "s");
  g.addNode("Collect", "col");
  g.setParamJson("c", "value", 0.25);
  g.setParamJson("s", "gain", -3.5);
  g.connect("c.out", "s.in");
  g.connect("s.out", "col.items", "forehead");
  g.setUi("s", {{"x", 120.5}, {"y", -40}, {"color", "#aa3300"}});
  g.metadata = {{"name", "round trip"}};
  test::TempDir dir;
  saveGraph(g, dir / "g.json");
  const Graph back = loadGraph(dir / "g.json", registry);
  EXPECT_EQ(graphToJson(back), graphToJson(g));
  EXPECT_EQ(back.node("s").params.getFloat("gain"), -3.5);
  EXPECT_EQ(back.node("col").inputs.at(0).key, "forehead");
  EXPECT_EQ(back.node("s").ui["color"], "#aa3300");
  EXPECT_EQ(back.baseDir, std::filesystem::absolute(dir.path()));
  MemoryCache mem(1 << 20);
  Evaluator ev(mem);
  EXPECT_EQ(ev.hashOf(back, "col"), ev.hashOf(g, "col")) << "a saved and reloaded graph computes the same results";
}

TEST_F(GraphFileTest, UpgradesAVersion1FileIncludingNodeParameters) {
  const Graph g = loadGraph(test::fixtures() / "graph_v1.json", registry);
  // Format v1 -> v2, then Scale v1 -> v2 renamed "factor" to "gain".
  EXPECT_EQ(g.node("gain").params.getFloat("gain"), 4.0);
  EXPECT_EQ(g.node("collect").inputs.at(0).key, "gain") << "v1 multi-input entries are keyed by their source";
  const json saved = graphToJson(g);
  EXPECT_EQ(saved["version"], kGraphFormatVersion);
  for (const auto& n : saved["nodes"]) {
    if (n["id"] == "gain") {
      EXPECT_EQ(n["type_version"], 2);
    }
  }
  MemoryCache mem(1 << 20);
  Evaluator ev(mem);
  auto v = std::static_pointer_cast<const ImageValue>(pullOutput(ev, g, "collect", "out"));
  EXPECT_FLOAT_EQ(v->image().at<float>(0, 0), 8.0f);
}

TEST_F(GraphFileTest, NewerFilesAndNodeVersionsAreRefused) {
  test::TempDir dir;
  std::ofstream(dir / "future.json") << R"({"format":"skingraph","version":99,"nodes":[]})";
  const std::string why = loadError(registry, dir / "future.json");
  EXPECT_NE(why.find("newer SkinGraph"), std::string::npos) << why;
  EXPECT_NE(why.find("future.json"), std::string::npos) << why;
  std::ofstream(dir / "node.json") << R"({"format":"skingraph","version":2,"nodes":[{"id":"s","type":"Scale","type_version":7}]})";
  EXPECT_NE(loadError(registry, dir / "node.json").find("Scale version 7"), std::string::npos);
}

TEST_F(GraphFileTest, WrongTypesOverflowsAndDeepNestingAreErrorsThatSayWhereNeverAborts) {
  test::TempDir dir;
  const std::string node = R"({"id":"c","type":"Constant"})";
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"format":"skingraph","version":1e400,"nodes":[]})", "number overflow"},
      {R"({"format":"skingraph","version":2,"nodes":[{"id":"c","type":"Constant","params":{"value":1e400}}]})", "number overflow"},
      {R"({"format":"skingraph","version":2,"nodes":[{"id":"c","type":"Constant","params":{"value":"high"}}]})",
       "(/nodes/0/params/value)"},
      {R"({"format":"skingraph","version":2,"nodes":[)" + node + R"(],"links":[{"from":"c.out","to":"c.out","key":5}]})",
       "(/links/0/key): \"key\" must be a string, not 5"},
      {R"({"format":"skingraph","version":2,"nodes":[)" + node + R"(],"links":[{"from":"c.out","to":"c.out","key":null}]})",
       "(/links/0/key)"},
      {R"({"format":"skingraph","version":2,"nodes":[{"id":"c","type":"Constant","ui":[1]}]})", "(/nodes/0/ui)"},
      {R"({"format":"skingraph","version":2,"metadata":{"exposed":[{"name":"a","targets":[5]}]},"nodes":[]})",
       "(/metadata/exposed/0/targets/0)"},
      {R"({"format":"skingraph","version":2,"metadata":{"exposed":[{"name":"a","targets":["c.value"],"min":"x"}]},"nodes":[)" + node + "]}",
       "(/metadata/exposed/0/min)"},
      {R"({"format":"skingraph","version":2,"metadata":{"exposed":[{"name":"a","targets":["c.value"],"doc":5}]},"nodes":[)" + node + "]}",
       "(/metadata/exposed/0/doc)"},
      {R"({"format":"skingraph","version":2,"metadata":{"outputs":[{"name":"a","from":5}]},"nodes":[]})", "(/metadata/outputs/0)"},
      {R"({"format":"skingraph","version":2,"metadata":{"outputs":[{"name":5,"from":"c.out"}]},"nodes":[]})", "(/metadata/outputs/0)"},
      {R"({"format":"skingraph","version":2,"metadata":{"inputs":[{"name":"a","to":null}]},"nodes":[]})", "(/metadata/inputs/0)"},
      {R"({"format":"skingraph","version":2,"nodes":[{"id":"c","type":"Constant","params":{"value":)" + deep + "}}]}",
       "nested more than 64 levels deep"},
      {R"({"format":"skingraph","version":2,"metadata":)" + std::string(100000, '{') + std::string(100000, '}') + R"(,"nodes":[]})",
       "nested more than 64 levels deep"},
  };
  for (const auto& [text, expected] : cases) {
    std::ofstream(dir / "bad.json") << text;
    std::string why;
    try {
      Graph g = loadGraph(dir / "bad.json", registry);
      presetInfo(g, "bad.json");  // metadata is read by presets
    } catch (const GraphError& e) {
      why = e.what();
    }  // anything else fails the test: an abort before this change
    EXPECT_NE(why.find(expected), std::string::npos) << "for " << text.substr(0, 160) << "\n got: " << why;
    EXPECT_NE(why.find("bad.json"), std::string::npos) << why;
  }
}

TEST_F(GraphFileTest, AParameterHoldingBytesThatAreNotUtf8FailsTheSaveCleanly) {
  // Found by fuzz_param_text: --set accepts any bytes for text and paths (file
  // names are bytes), and the save then threw a library exception.
  test::TempDir dir;
  Graph g(registry);
  g.addNode("Sink", "out");
  g.setParamText("out", "path", "caf\xe9.txt");
  std::ofstream(dir / "g.json") << R"({"format":"skingraph","version":2,"nodes":[]})";
  try {
    saveGraph(g, dir / "g.json");
    FAIL() << "saved bytes that JSON cannot hold";
  } catch (const GraphError& e) {
    EXPECT_NE(std::string(e.what()).find("g.json: cannot be saved: a parameter holds text that is not valid UTF-8"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(test::readText(dir / "g.json"), R"({"format":"skingraph","version":2,"nodes":[]})") << "the previous file is unchanged";
}

TEST_F(GraphFileTest, OnlyRegularFilesOfBoundedSizeAreReadAsGraphs) {
  test::TempDir dir;
  EXPECT_NE(loadError(registry, "/dev/zero").find("not a regular file"), std::string::npos);
  ASSERT_EQ(::mkfifo((dir / "pipe.json").c_str(), 0600), 0);
  EXPECT_NE(loadError(registry, dir / "pipe.json").find("not a regular file"), std::string::npos) << "a FIFO is refused, not opened";
  std::filesystem::create_directories(dir / "folder.json");
  EXPECT_NE(loadError(registry, dir / "folder.json").find("not a regular file"), std::string::npos);
  {
    std::ofstream big(dir / "big.json");
    big.seekp(static_cast<std::streamoff>(kMaxGraphFileBytes) + 1);
    big << ' ';
  }
  EXPECT_NE(loadError(registry, dir / "big.json").find("larger than 64 MiB"), std::string::npos);
}

TEST_F(GraphFileTest, AHundredThousandNodeChainLoadsAndCooksWithoutRecursion) {
  // Loading checks cycles once for the whole file, and planning keeps its own
  // stack: neither costs per link what the graph costs, nor recurses per node.
  constexpr int kChain = 100000;
  nlohmann::json nodes = nlohmann::json::array({{{"id", "c"}, {"type", "Constant"}, {"params", {{"value", 1.0}, {"size", 1}}}}});
  nlohmann::json links = nlohmann::json::array();
  std::string prev = "c";
  for (int i = 0; i < kChain; ++i) {
    const std::string id = "s" + std::to_string(i);
    nodes.push_back({{"id", id}, {"type", "Scale"}, {"params", {{"gain", 1.0}}}});
    links.push_back({{"from", prev + ".out"}, {"to", id + ".in"}});
    prev = id;
  }
  Graph g = graphFromJson({{"format", "skingraph"}, {"version", 2}, {"nodes", nodes}, {"links", links}}, registry, "chain.json");
  EXPECT_EQ(g.nodes().size(), static_cast<std::size_t>(kChain + 1));
  MemoryCache cache(64 << 20);
  Evaluator evaluator(cache);
  const CookResult r = evaluator.cook(g, {prev});
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.computed, kChain + 1);
  // A quadratic load or plan would run into ctest's time limit; its speed is
  // bench/'s business (docs/reliability.md gives the measured seconds).
}

TEST_F(GraphFileTest, GraphsOverTheNodeOrLinkLimitAreRefusedBeforeAnyNodeIsBuilt) {
  nlohmann::json nodes = nlohmann::json::array();
  for (std::size_t i = 0; i <= kMaxGraphNodes; ++i) nodes.push_back({{"id", "n"}, {"type", "NoSuchType"}});
  try {
    graphFromJson({{"format", "skingraph"}, {"version", 2}, {"nodes", nodes}}, registry, "huge.json");
    FAIL() << "a graph over the node limit loaded";
  } catch (const GraphError& e) {
    EXPECT_NE(std::string(e.what()).find("huge.json: 200001 nodes, over the limit of 200000"), std::string::npos) << e.what();
  }
  nlohmann::json links = nlohmann::json::array();
  for (std::size_t i = 0; i <= kMaxGraphLinks; ++i) links.push_back(nullptr);
  try {
    graphFromJson({{"format", "skingraph"}, {"version", 2}, {"nodes", nlohmann::json::array()}, {"links", links}}, registry, "dense.json");
    FAIL() << "a graph over the link limit loaded";
  } catch (const GraphError& e) {
    EXPECT_NE(std::string(e.what()).find("dense.json: 1000001 links, over the limit of 1000000"), std::string::npos) << e.what();
  }
}

TEST_F(GraphFileTest, ACycleInAFileIsRefusedNamingANodeOnIt) {
  test::TempDir dir;
  std::ofstream(dir / "cycle.json") << R"({"format":"skingraph","version":2,"nodes":[
    {"id":"c","type":"Constant"},{"id":"a","type":"Add"},{"id":"b","type":"Scale"}],
    "links":[{"from":"c.out","to":"a.a"},{"from":"b.out","to":"a.b"},{"from":"a.out","to":"b.in"}]})";
  const std::string why = loadError(registry, dir / "cycle.json");
  EXPECT_NE(why.find("cycle.json: the links make a cycle through node '"), std::string::npos) << why;
  std::ofstream(dir / "self.json") << R"({"format":"skingraph","version":2,"nodes":[{"id":"b","type":"Scale"}],
    "links":[{"from":"b.out","to":"b.in"}]})";
  EXPECT_NE(loadError(registry, dir / "self.json").find("cycle"), std::string::npos);
}

TEST_F(GraphFileTest, VersionsAreExactIntegersNeverWrappedOrConverted) {
  test::TempDir dir;
  const std::vector<std::pair<std::string, std::string>> cases = {
      // 2^32 + 2 once read as 2 through an int conversion.
      {R"({"format":"skingraph","version":4294967298,"nodes":[]})", "newer SkinGraph (format version 4294967298)"},
      {R"({"format":"skingraph","version":18446744073709551615,"nodes":[]})", "newer SkinGraph"},
      {R"({"format":"skingraph","version":-4294967294,"nodes":[]})", "versions start at 1"},
      {R"({"format":"skingraph","version":2.0,"nodes":[]})", "\"version\" must be an integer, not 2.0"},
      {R"({"format":"skingraph","version":"2","nodes":[]})", "must be an integer"},
      {R"({"format":"skingraph","version":null,"nodes":[]})", "must be an integer"},
      {R"({"format":5,"version":2,"nodes":[]})", "not a SkinGraph graph"},
      {R"({"format":null,"version":2,"nodes":[]})", "not a SkinGraph graph"},
      {R"({"format":"skingraph","version":2,"nodes":[{"id":"s","type":"Scale","type_version":4294967298}]})",
       "node 's' (/nodes/0/type_version): written for Scale version 4294967298"},
      {R"({"format":"skingraph","version":2,"nodes":[{"id":"s","type":"Scale","type_version":"1"}]})",
       "node 's' (/nodes/0/type_version): \"type_version\" must be an integer"},
      {R"({"format":"skingraph","version":2,"nodes":[{"id":"s","type":"Scale","type_version":null}]})",
       "node 's' (/nodes/0/type_version): \"type_version\" must be an integer"},
      {R"({"format":"skingraph","version":1,"nodes":[{"id":"s","type":"Scale","type_version":"x"}]})",
       "node 's' (/nodes/0/type_version): \"type_version\" must be an integer"},
  };
  for (const auto& [text, expected] : cases) {
    std::ofstream(dir / "v.json") << text;
    const std::string why = loadError(registry, dir / "v.json");
    EXPECT_NE(why.find(expected), std::string::npos) << "for " << text << "\n got: " << why;
    EXPECT_NE(why.find("v.json"), std::string::npos) << why;
  }
}

TEST_F(GraphFileTest, MalformedFilesGetMessagesThatSayWhere) {
  test::TempDir dir;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"{not json", "invalid JSON"},
      {R"({"format":"other","version":1,"nodes":[]})", "not a SkinGraph graph"},
      {R"({"format":"skingraph","version":2,"nodes":[{"id":"x","type":"Nope"}]})", "node 'x' (/nodes/0/type): unknown node type 'Nope'"},
      {R"({"format":"skingraph","version":2,"nodes":[{"id":"c","type":"Constant","params":{"value":"high"}}]})",
       "node 'c' parameter 'value'"},
      {R"({"format":"skingraph","version":2,"nodes":[{"id":"c","type":"Constant"}],"links":[{"from":"c.out","to":"d.in"}]})",
       "link 0 (/links/0): no node 'd'"},
      {R"({"format":"skingraph","version":2,"nodes":[{"id":"c","type":"Constant"}],"links":[{"from":"cout","to":"d.in"}]})",
       "expected NODE.PORT"},
  };
  for (const auto& [text, expected] : cases) {
    std::ofstream(dir / "bad.json") << text;
    const std::string why = loadError(registry, dir / "bad.json");
    EXPECT_NE(why.find(expected), std::string::npos) << "for " << text << "\n got: " << why;
  }
  EXPECT_NE(loadError(registry, dir / "absent.json").find("cannot open"), std::string::npos);
}

TEST_F(GraphFileTest, AKillDuringSaveLeavesThePreviousFileIntact) {
  test::TempDir dir;
  const auto path = dir / "graph.json";
  const std::string previous = R"({"format":"skingraph","version":2,"nodes":[]})";
  std::ofstream(path) << previous;
  const std::string huge(256u << 20, 'x');  // long enough to be caught mid-write
  for (int attempt = 0; attempt < 3; ++attempt) {
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      writeFileAtomically(path, huge);
      ::_exit(0);
    }
    ::usleep(20000 + attempt * 30000);
    ::kill(child, SIGKILL);
    int status = 0;
    ::waitpid(child, &status, 0);
    const std::string now = test::readText(path);
    EXPECT_TRUE(now == previous || now == huge) << "a partial file of " << now.size() << " bytes replaced the graph";
    if (now == huge) std::ofstream(path, std::ios::trunc) << previous;
  }
  // Leftover temporaries never masquerade as the graph itself.
  EXPECT_EQ(test::readText(path), previous);
}

TEST_F(GraphFileTest, RelativePathsResolveAgainstTheGraphFolder) {
  NodeRegistry r;
  NodeTypeInfo t;
  t.name = "Where";
  t.params = {ParamSpec::file("path", "x", FileRole::Read, "")};
  t.outputs = {{"out", ValueType::Report, ""}};
  t.kernel = std::make_shared<FunctionKernel>([](ComputeContext& ctx) {
    ctx.setOutput("out", std::make_shared<ReportValue>(json{{"resolved", ctx.resolveInputPath(ctx.params().getString("path")).string()}}));
  });
  r.add(t);
  test::TempDir dir;
  std::filesystem::create_directories(dir / "sub");
  std::ofstream(dir / "sub" / "g.json") << R"({"format":"skingraph","version":2,"nodes":[{"id":"w","type":"Where","params":{"path":"photos/a.png"}}]})";
  const Graph g = loadGraph(dir / "sub" / "g.json", r);
  MemoryCache mem(1 << 20);
  Evaluator ev(mem);
  const auto rep = std::static_pointer_cast<const ReportValue>(pullOutput(ev, g, "w", "out"));
  EXPECT_EQ(rep->doc()["resolved"], (std::filesystem::absolute(dir / "sub") / "photos/a.png").string());
}
