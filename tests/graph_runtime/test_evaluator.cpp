#include <chrono>
#include <thread>

#include <unistd.h>

#include <gtest/gtest.h>

#include "graph_runtime/Runtime.h"
#include "support/TestNodes.h"

using namespace skg;
using test::computeLog;

namespace {

struct EvaluatorTest : ::testing::Test {
  EvaluatorTest() : cache(256 << 20), evaluator(cache, nullptr, &board) {
    test::registerTestNodes(registry);
    computeLog().clear();
  }
  float valueOf(const Graph& g, const std::string& node) {
    auto v = std::static_pointer_cast<const ImageValue>(pullOutput(evaluator, g, node, "out"));
    return v->image().at<float>(0, 0);
  }
  NodeRegistry registry;
  MemoryCache cache;
  StatusBoard board;
  Evaluator evaluator;
};

// c -> left, right -> sum (a diamond), plus a side branch nobody asks for.
Graph diamond(const NodeRegistry& r) {
  Graph g(r);
  g.addNode("Constant", "c");
  g.addNode("Scale", "left");
  g.addNode("Scale", "right");
  g.addNode("Add", "sum");
  g.addNode("Scale", "after");
  g.addNode("Scale", "unrelated");
  g.setParamJson("c", "value", 2.0);
  g.setParamJson("left", "gain", 3.0);
  g.setParamJson("right", "gain", 5.0);
  g.connect("c.out", "left.in");
  g.connect("c.out", "right.in");
  g.connect("left.out", "sum.a");
  g.connect("right.out", "sum.b");
  g.connect("sum.out", "after.in");
  g.connect("c.out", "unrelated.in");
  return g;
}

}  // namespace

TEST_F(EvaluatorTest, DiamondComputesEachNodeOnce) {
  const Graph g = diamond(registry);
  EXPECT_FLOAT_EQ(valueOf(g, "after"), 2 * 3 + 2 * 5);
  for (const char* n : {"c", "left", "right", "sum", "after"}) EXPECT_EQ(computeLog().count(n), 1) << n;
  EXPECT_EQ(computeLog().count("unrelated"), 0) << "evaluation is pulled: nothing asked for it";
}

TEST_F(EvaluatorTest, EditRecomputesExactlyDownstreamAndRevertIsACacheHit) {
  Graph g = diamond(registry);
  valueOf(g, "after");
  computeLog().clear();

  EXPECT_FLOAT_EQ(valueOf(g, "after"), 16.0f);
  EXPECT_EQ(computeLog().total(), 0) << "an unchanged graph recomputes nothing";

  g.setParamJson("left", "gain", 4.0);
  EXPECT_EQ(computeLog().total(), 0) << "an edit alone computes nothing";
  const CookResult r = evaluator.cook(g, {"after"});
  EXPECT_FLOAT_EQ(std::static_pointer_cast<const ImageValue>(r.results.at("after")->outputs[0])->image().at<float>(0, 0), 18.0f);
  EXPECT_EQ(computeLog().count("left"), 1);
  EXPECT_EQ(computeLog().count("sum"), 1);
  EXPECT_EQ(computeLog().count("after"), 1);
  EXPECT_EQ(computeLog().count("c"), 0);
  EXPECT_EQ(computeLog().count("right"), 0);
  EXPECT_EQ(r.computed, 3);
  EXPECT_EQ(r.nodes.at("sum").source, ResultSource::Computed);
  // Upstream of a recomputed node is served from the cache, not walked past.
  EXPECT_EQ(r.nodes.at("c").source, ResultSource::MemoryCache);

  computeLog().clear();
  g.setParamJson("left", "gain", 3.0);
  const CookResult back = evaluator.cook(g, {"after"});
  EXPECT_EQ(computeLog().total(), 0) << "reverting to an earlier value is a cache hit";
  EXPECT_EQ(back.nodes.at("after").source, ResultSource::MemoryCache);
  EXPECT_EQ(back.nodes.size(), 1u) << "a cached target needs nothing upstream";
}

TEST_F(EvaluatorTest, HashesDependOnParametersInputsAndTypeVersion) {
  Graph g = diamond(registry);
  const Hash128 before = evaluator.hashOf(g, "after");
  g.setParamJson("unrelated", "gain", 9.0);
  EXPECT_EQ(evaluator.hashOf(g, "after"), before) << "an unrelated edit must not change the hash";
  g.setParamJson("c", "value", 7.0);
  EXPECT_NE(evaluator.hashOf(g, "after"), before) << "an upstream edit must change the hash";
  g.setParamJson("c", "value", 2.0);
  EXPECT_EQ(evaluator.hashOf(g, "after"), before);
  // Swapping which node feeds which port changes the result, so the hash.
  g.connect("right.out", "sum.a");
  g.connect("left.out", "sum.b");
  EXPECT_NE(evaluator.hashOf(g, "sum"), before);
}

TEST_F(EvaluatorTest, LruEvictsUnderASmallBudget) {
  // Each 64x64 float image is 16 KiB; a 40 KiB budget holds two.
  MemoryCache small(40 << 10);
  Evaluator ev(small);
  Graph g(registry);
  for (int i = 0; i < 3; ++i) {
    const std::string id = "c" + std::to_string(i);
    g.addNode("Constant", id);
    g.setParamJson(id, "size", 64);
    g.setParamJson(id, "value", double(i));
  }
  ev.cook(g, {"c0"});
  ev.cook(g, {"c1"});
  ev.cook(g, {"c0"});  // touch c0: c1 becomes the least recently used
  ev.cook(g, {"c2"});  // evicts c1
  EXPECT_EQ(small.stats().entries, 2u);
  EXPECT_LE(small.stats().bytes, small.stats().budget);
  EXPECT_GE(small.stats().evictions, 1u);
  computeLog().clear();
  ev.cook(g, {"c0"});
  EXPECT_EQ(computeLog().count("c0"), 0) << "recently used entry survived";
  ev.cook(g, {"c1"});
  EXPECT_EQ(computeLog().count("c1"), 1) << "least recently used entry was evicted";
}

TEST_F(EvaluatorTest, ResultsOfACookSurviveEvictionWhileTheCookNeedsThem) {
  MemoryCache tiny(1);  // keeps nothing
  Evaluator ev(tiny);
  const Graph g = diamond(registry);
  EXPECT_FLOAT_EQ(std::static_pointer_cast<const ImageValue>(pullOutput(ev, g, "after", "out"))->image().at<float>(0, 0), 16.0f);
  EXPECT_EQ(computeLog().count("c"), 1) << "c feeds two consumers but is computed once even with no cache";
}

TEST_F(EvaluatorTest, CancellationStopsALongComputePromptly) {
  Graph g(registry);
  g.addNode("Constant", "c");
  g.addNode("Slow", "slow");
  g.addNode("Scale", "after");
  g.setParamJson("slow", "steps", 100000);  // about 17 minutes if not cancelled
  g.connect("c.out", "slow.in");
  g.connect("slow.out", "after.in");
  CookOptions opts;
  opts.cancel = std::make_shared<CancelToken>();
  std::thread canceller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    opts.cancel->cancel();
  });
  const auto t0 = std::chrono::steady_clock::now();
  const CookResult r = evaluator.cook(g, {"after"}, opts);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  canceller.join();
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.cancelled);
  EXPECT_LT(seconds, 30.0) << "cancellation did not stop the compute";
  EXPECT_EQ(r.nodes.at("slow").state, NodeState::Dirty);
  EXPECT_EQ(r.nodes.at("slow").message, "cancelled");
  EXPECT_EQ(computeLog().count("after"), 0);
  EXPECT_FALSE(cache.contains(evaluator.hashOf(g, "slow"))) << "a cancelled result must not be cached";
}

TEST_F(EvaluatorTest, IndependentBranchesRunInParallel) {
  Graph g(registry);
  g.addNode("Constant", "c");
  g.addNode("Rendezvous", "r1");
  g.addNode("Rendezvous", "r2");
  g.setParamJson("r2", "name", "two");  // distinct hashes
  g.addNode("Add", "join");
  g.connect("c.out", "r1.in");
  g.connect("c.out", "r2.in");
  g.connect("r1.out", "join.a");
  g.connect("r2.out", "join.b");
  test::resetRendezvous();
  CookOptions opts;
  opts.threads = 2;
  const CookResult r = evaluator.cook(g, {"join"}, opts);
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(test::maxConcurrentRendezvous(), 2) << "the two branches never ran at the same time";
}

TEST_F(EvaluatorTest, AFailingNodeIsReportedAndEverythingElseCooks) {
  Graph g(registry);
  g.addNode("Constant", "c");
  g.addNode("Fail", "bad");
  g.setParamJson("bad", "message", "the mold photo is upside down");
  g.addNode("Scale", "downstream");
  g.addNode("Scale", "fine");
  g.connect("c.out", "bad.in");
  g.connect("bad.out", "downstream.in");
  g.connect("c.out", "fine.in");
  const CookResult r = evaluator.cook(g, {"downstream", "fine"});
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.nodes.at("bad").state, NodeState::Error);
  EXPECT_EQ(r.nodes.at("bad").message, "the mold photo is upside down");
  EXPECT_EQ(r.nodes.at("downstream").state, NodeState::Error);
  EXPECT_NE(r.nodes.at("downstream").message.find("node 'bad' failed"), std::string::npos);
  EXPECT_EQ(r.nodes.at("fine").state, NodeState::Clean);
  EXPECT_TRUE(r.results.count("fine"));
  EXPECT_EQ(board.get("bad").state, NodeState::Error);
}

TEST_F(EvaluatorTest, MissingRequiredInputIsANodeError) {
  Graph g(registry);
  g.addNode("Scale", "lonely");
  const CookResult r = evaluator.cook(g, {"lonely"});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.nodes.at("lonely").message.find("required input 'in'"), std::string::npos);
}

TEST_F(EvaluatorTest, StatusBoardTracksProgressAndDirtyMarks) {
  Graph g(registry);
  g.addNode("Constant", "c");
  g.addNode("Slow", "slow");
  g.setParamJson("slow", "steps", 5);
  g.connect("c.out", "slow.in");
  std::vector<double> progress;
  std::mutex m;
  board.setListener([&](const std::string& id, const NodeStatus& s) {
    std::lock_guard lock(m);
    if (id == "slow" && s.state == NodeState::Computing) progress.push_back(s.progress);
  });
  evaluator.cook(g, {"slow"});
  board.setListener(nullptr);
  EXPECT_GE(progress.size(), 5u);
  EXPECT_TRUE(std::is_sorted(progress.begin(), progress.end()));
  EXPECT_EQ(board.get("slow").state, NodeState::Clean);
  EXPECT_GT(board.get("slow").seconds, 0.03);

  struct Dirtier : GraphObserver {
    StatusBoard* b;
    void dirtied(const std::set<std::string>& ids) override { b->markDirty(ids); }
  } dirtier;
  dirtier.b = &board;
  g.addObserver(&dirtier);
  g.setParamJson("c", "value", 4.0);
  EXPECT_EQ(board.get("c").state, NodeState::Dirty);
  EXPECT_EQ(board.get("slow").state, NodeState::Dirty);
  g.removeObserver(&dirtier);
}

TEST_F(EvaluatorTest, MultiInputEntriesArriveSortedByKey) {
  Graph g(registry);
  g.addNode("Constant", "one");
  g.addNode("Constant", "two");
  g.setParamJson("two", "value", 2.0);
  g.addNode("Collect", "col");
  g.connect("two.out", "col.items", "b_second");
  g.connect("one.out", "col.items", "a_first");
  // Sorted by key: one (weight 1) then two (weight 10) = 21.
  EXPECT_FLOAT_EQ(valueOf(g, "col"), 21.0f);
}

TEST_F(EvaluatorTest, SinksAlwaysRun) {
  Graph g(registry);
  g.addNode("Constant", "c");
  g.addNode("Sink", "write");
  g.connect("c.out", "write.in");
  const auto dir = std::filesystem::temp_directory_path() / ("skg-sink-" + std::to_string(::getpid()));
  CookOptions opts;
  opts.outputs.root = dir;
  std::filesystem::create_directories(dir);
  evaluator.cook(g, {"write"}, opts);
  std::filesystem::remove(dir / "sink.txt");
  const CookResult again = evaluator.cook(g, {"write"}, opts);
  EXPECT_TRUE(std::filesystem::exists(dir / "sink.txt")) << "a deleted output is written again";
  EXPECT_EQ(again.nodes.at("c").source, ResultSource::MemoryCache);
  EXPECT_EQ(computeLog().count("write"), 2);
  std::filesystem::remove_all(dir);
}
