// Runtime overhead, measured on graphs of trivially cheap nodes so that only
// hashing, cache lookups, scheduling and bookkeeping are timed.
//
//   bench_runtime --benchmark_filter=Recook   re-cook of an unchanged 1,000-node graph (target <= 5 ms)
//   bench_runtime --benchmark_filter=PerNode  overhead per computed node (target <= 20 us)
#include "BenchMain.h"

#include "graph_runtime/Runtime.h"

using namespace skg;

namespace {

// A node whose compute does (almost) nothing: a shared 1x1 image.
void registerCheapNodes(NodeRegistry& r) {
  static const ValuePtr pixel = std::make_shared<ImageValue>(cv::Mat(1, 1, CV_32FC1, cv::Scalar(1.0f)));
  NodeTypeInfo src;
  src.name = "CheapSource";
  src.outputs = {{"out", ValueType::Image, ""}};
  src.params = {ParamSpec::real("value", 0.0, -1e9, 1e9, ""), ParamSpec::text("label", "", "")};
  src.kernel = std::make_shared<FunctionKernel>([](ComputeContext& ctx) { ctx.setOutput("out", pixel); });
  r.add(src);
  NodeTypeInfo op;
  op.name = "CheapOp";
  op.inputs = {{"a", {ValueType::Image}, true, false, ""}, {"b", {ValueType::Image}, false, false, ""}};
  op.outputs = {{"out", ValueType::Image, ""}};
  op.params = {ParamSpec::real("gain", 1.0, -1e9, 1e9, ""), ParamSpec::integer("mode", 0, 0, 10, ""),
               ParamSpec::choice("blend", "add", {"add", "mul"}, "")};
  op.kernel = std::make_shared<FunctionKernel>([](ComputeContext& ctx) { ctx.setOutput("out", ctx.inputValue("a")); });
  r.add(op);
}

// `n` nodes: 10 sources, then layers where each node reads two earlier nodes,
// so the graph is wide and deep like a real one. Returns the last node.
std::string buildGraph(Graph& g, int n, double salt) {
  std::vector<std::string> ids;
  for (int i = 0; i < 10; ++i) {
    ids.push_back(g.addNode("CheapSource", "s" + std::to_string(i)));
    g.setParamJson(ids.back(), "value", salt + i);
  }
  for (int i = 10; i < n; ++i) {
    const std::string id = g.addNode("CheapOp", "op" + std::to_string(i));
    g.setParamJson(id, "gain", double(i));
    g.connect(ids[i - 1], "out", id, "a");
    g.connect(ids[(i * 7) % (i - 1)], "out", id, "b");
    ids.push_back(id);
  }
  return ids.back();
}

void BM_RecookUnchanged1000(benchmark::State& state) {
  NodeRegistry r;
  registerCheapNodes(r);
  Graph g(r);
  const std::string last = buildGraph(g, 1000, 0.0);
  // Every node is requested, as the editor's thumbnails do: nothing may be skipped.
  std::vector<std::string> all;
  for (const auto& [id, _] : g.nodes()) all.push_back(id);
  MemoryCache cache(1ull << 30);
  Evaluator ev(cache);
  ev.cook(g, all);
  for (auto _ : state) {
    CookResult res = ev.cook(g, all);
    if (res.computed != 0 || !res.ok) state.SkipWithError("unchanged graph recomputed");
    benchmark::DoNotOptimize(res);
  }
  state.counters["nodes"] = 1000;
}
BENCHMARK(BM_RecookUnchanged1000)->Unit(benchmark::kMillisecond);

void BM_PerNodeOverhead(benchmark::State& state) {
  NodeRegistry r;
  registerCheapNodes(r);
  const int n = static_cast<int>(state.range(0));
  MemoryCache cache(1ull << 30);
  Evaluator ev(cache);
  double salt = 0.0;
  Graph g(r);
  const std::string last = buildGraph(g, n, salt);
  std::size_t computed = 0;
  for (auto _ : state) {
    // A new source value changes every hash: the whole graph recomputes.
    state.PauseTiming();
    salt += 1000.0;
    for (int i = 0; i < 10; ++i) g.setParamJson("s" + std::to_string(i), "value", salt + i);
    cache.clear();
    state.ResumeTiming();
    CookResult res = ev.cook(g, {last});
    computed += static_cast<std::size_t>(res.computed);
  }
  // Seconds per computed node (printed with an SI suffix: "1.9u" = 1.9 us).
  state.counters["per_node"] = benchmark::Counter(static_cast<double>(computed), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_PerNodeOverhead)->Arg(1000)->Unit(benchmark::kMillisecond);

}  // namespace

SKINGRAPH_BENCHMARK_MAIN()
