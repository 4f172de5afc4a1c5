// The whole chain from virtual molds to the 4096x2048 face map, growth
// included (presets/full_face.json up to CurveSpline), on all cores, cold
// caches: target <= 90 s with peak memory <= 3 GB (peak RSS counter, MiB;
// run one benchmark per process to read it: --benchmark_filter=FaceMap).
#include <sys/resource.h>

#include "BenchMain.h"
#include "BuiltinNodes.h"
#include "graph_runtime/Runtime.h"
#include "graph_runtime/values/NormalMapValue.h"
#include "io/ImageFile.h"
#include "io/NormalEncoding.h"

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

// The default graph cooked once up to the face map: the inputs of the
// CurveSpline and save benchmarks (real grown maps, not noise: deflate's
// speed depends on the data).
struct FaceFixture {
  NodeRegistry registry = builtinRegistry();
  Graph graph = loadGraph(std::filesystem::path(SKINGRAPH_PRESETS) / "full_face.json", registry);
  MemoryCache cache{8ull << 30};
  Evaluator evaluator{cache};
  std::shared_ptr<const NormalMapValue> face;
  static NodeRegistry builtinRegistry() {
    NodeRegistry r;
    registerBuiltinNodes(r);
    return r;
  }
  FaceFixture() {
    face = std::static_pointer_cast<const NormalMapValue>(pullOutput(evaluator, graph, "spline", "normals"));
  }
};

FaceFixture& faceFixture() {
  static FaceFixture f;
  return f;
}

// CurveSpline alone at 4096x2048 with the default graph's four grown
// regions (its inputs cached; a new seed each iteration forces the node).
void BM_CurveSpline4096x2048(benchmark::State& state) {
  FaceFixture& f = faceFixture();
  Graph g = f.graph;
  int seed = 100;
  for (auto _ : state) {
    g.setParam("spline", "seed", ParamValue(static_cast<std::int64_t>(++seed)));
    const CookResult r = f.evaluator.cook(g, {"spline"});
    if (!r.ok || r.computed != 1) state.SkipWithError("the spline alone did not cook");
  }
}
BENCHMARK(BM_CurveSpline4096x2048)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);

// CurveSpline and TangentSpaceBake after an edit to one region's growth
// (its seed), keeping partial results as the editor does: the spline's own
// time (manual time) and the bake's (counter bake_ms), from the edit's cook
// (the region's growth is computed again first and not counted), with the
// tiles each computed again.
void BM_CurveSplineAfterOneRegionEdit(benchmark::State& state) {
  FaceFixture& f = faceFixture();
  const std::string region = std::vector<std::string>{"forehead", "nose", "cheek", "chin"}[static_cast<std::size_t>(state.range(0))];
  Graph g = f.graph;
  int seed = 500;
  if (!f.evaluator.cook(g, {"spline", "bake_mikktspace"}).ok) state.SkipWithError("the bake did not cook");  // every tile cached once
  double bakeMs = 0;
  for (auto _ : state) {
    g.setParam("grow_" + region, "seed", ParamValue(static_cast<std::int64_t>(++seed)));
    const CookResult r = f.evaluator.cook(g, {"spline", "bake_mikktspace"});
    if (!r.ok) state.SkipWithError("the edit did not cook");
    const NodeStatus& s = r.nodes.at("spline");
    const NodeStatus& b = r.nodes.at("bake_mikktspace");
    state.SetIterationTime(s.seconds);
    bakeMs += b.seconds * 1000.0;
    state.counters["tiles_computed"] = s.report.value("tiles_computed", 0);
    state.counters["tiles"] = s.report.value("tiles", 0);
    state.counters["bake_tiles_computed"] = b.report.value("tiles_computed", 0);
  }
  state.counters["bake_ms"] = bakeMs / double(state.iterations());
  state.SetLabel(region);
}
BENCHMARK(BM_CurveSplineAfterOneRegionEdit)->DenseRange(0, 3)->Unit(benchmark::kMillisecond)->UseManualTime()->Iterations(3);

// Writing the face map as SaveImage does by default: float EXR of the raw
// normals, 16-bit PNG of the encoded ones.
void BM_SaveFaceMapExr(benchmark::State& state) {
  FaceFixture& f = faceFixture();
  const auto path = std::filesystem::temp_directory_path() / "skingraph-bench-face.exr";
  ImageWriteOptions opts;
  opts.isData = true;
  for (auto _ : state) writeImageFile(path, f.face->normals(), opts);
  std::filesystem::remove(path);
}
BENCHMARK(BM_SaveFaceMapExr)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);

// The EXR encoding alone, in memory (the file write is the difference).
void BM_EncodeFaceMapExr(benchmark::State& state) {
  FaceFixture& f = faceFixture();
  ImageWriteOptions opts;
  opts.isData = true;
  for (auto _ : state) benchmark::DoNotOptimize(encodeImage("face.exr", f.face->normals(), opts));
}
BENCHMARK(BM_EncodeFaceMapExr)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);

void BM_SaveFaceMapPng(benchmark::State& state) {
  FaceFixture& f = faceFixture();
  const auto path = std::filesystem::temp_directory_path() / "skingraph-bench-face.png";
  ImageWriteOptions opts;
  opts.isData = true;
  for (auto _ : state) writeImageFile(path, encodeNormals(f.face->normals(), NormalConvention::OpenGL), opts);
  std::filesystem::remove(path);
}
BENCHMARK(BM_SaveFaceMapPng)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);

}  // namespace

SKINGRAPH_BENCHMARK_MAIN()
