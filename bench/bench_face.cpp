// The whole chain from virtual molds to the 4096x2048 face map, growth
// included (presets/full_face.json up to CurveSpline), on all cores, cold
// caches: target <= 90 s with peak memory <= 3 GB (peak RSS counter, MiB;
// run one benchmark per process to read it: --benchmark_filter=FaceMap).
#include <sys/resource.h>

#include "BenchMain.h"
#include "BuiltinNodes.h"
#include "graph_runtime/Runtime.h"

using namespace skg;

namespace {

void BM_FaceMap4096x2048(benchmark::State& state) {
  NodeRegistry registry;
  registerBuiltinNodes(registry);
  const Graph g = loadGraph(std::filesystem::path(SKINGRAPH_PRESETS) / "full_face.json", registry);
  for (auto _ : state) {
    MemoryCache cache(8ull << 30);
    Evaluator ev(cache);
    const CookResult r = ev.cook(g, {"spline"});
    if (!r.ok) state.SkipWithError("the face map did not cook");
  }
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  state.counters["peak_rss_MiB"] = u.ru_maxrss / 1024.0;
}
BENCHMARK(BM_FaceMap4096x2048)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

// The whole default graph at full size, every sink (maps, albedo, labels, the
// two 1280x960 renders), written to a temporary folder.
void BM_FullFaceGraph(benchmark::State& state) {
  NodeRegistry registry;
  registerBuiltinNodes(registry);
  const Graph g = loadGraph(std::filesystem::path(SKINGRAPH_PRESETS) / "full_face.json", registry);
  const auto out = std::filesystem::temp_directory_path() / "skingraph-bench-full-face";
  std::filesystem::create_directories(out);
  for (auto _ : state) {
    MemoryCache cache(8ull << 30);
    Evaluator ev(cache);
    CookOptions opts;
    opts.outputs.root = out;
    if (!ev.cook(g, g.sinks(), opts).ok) state.SkipWithError("the default graph did not cook");
  }
  std::filesystem::remove_all(out);
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  state.counters["peak_rss_MiB"] = u.ru_maxrss / 1024.0;
}
BENCHMARK(BM_FullFaceGraph)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace

SKINGRAPH_BENCHMARK_MAIN()
