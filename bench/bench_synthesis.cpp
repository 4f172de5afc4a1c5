// Synthesis speed from a 256^2 VirtualMold exemplar, on all cores:
//   fast (patch) 1024^2 <= 8 s; Wei-Levoy TSVQ 1024^2 <= 60 s;
//   fast 4096x2048 <= 60 s (stretch 15 s) with peak memory <= 2 GB.
// Peak memory is the process's maximum resident set (getrusage), reported as
// a counter in MiB; run one benchmark per process to read it per size:
//   bench_synthesis --benchmark_filter=Patch4096
#include <sys/resource.h>

#include <chrono>

#include <opencv2/imgproc.hpp>

#include "BenchMain.h"

#include "capture/VirtualMold.h"
#include "synthesis/PatchSynthesis.h"
#include "synthesis/WeiLevoy.h"

using namespace skg;

namespace {

const cv::Mat& exemplar() {
  static const cv::Mat ex = [] {
    MoldOptions o;
    o.region = SkinRegion::Nose;
    o.size = 256;
    return normalsFromHeight(moldHeight(o));
  }();
  return ex;
}

double peakRssMiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

void runPatch(benchmark::State& state, int w, int h) {
  PatchSynthesisOptions o;
  o.width = w;
  o.height = h;
  for (auto _ : state) {
    benchmark::DoNotOptimize(synthesizePatches(exemplar(), {}, o));
    ++o.seed;
  }
  state.counters["peak_rss_MiB"] = peakRssMiB();
  state.counters["per_px"] = benchmark::Counter(double(w) * h * state.iterations(), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_Patch1024(benchmark::State& state) { runPatch(state, 1024, 1024); }
BENCHMARK(BM_Patch1024)->Unit(benchmark::kSecond)->UseRealTime();

void BM_Patch4096x2048(benchmark::State& state) { runPatch(state, 4096, 2048); }
BENCHMARK(BM_Patch4096x2048)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

void BM_WeiLevoyTsvq1024(benchmark::State& state) {
  WeiLevoyOptions o;
  o.width = o.height = 1024;
  o.search = NeighborhoodSearch::Tsvq;
  for (auto _ : state) benchmark::DoNotOptimize(synthesizeWeiLevoy(exemplar(), {}, o));
  state.counters["peak_rss_MiB"] = peakRssMiB();
}
BENCHMARK(BM_WeiLevoyTsvq1024)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

// Calibrates SynthesizeNode's kSecondsPerDistanceTerm (the cost estimate
// behind --max-seconds): seconds per term that estimateWeiLevoyWork counts,
// from a 128^2 exemplar. Arg 0: exhaustive to 64^2; 1: TSVQ to 512^2.
void BM_WeiLevoyCostCalibration(benchmark::State& state) {
  const bool tsvq = state.range(0) == 1;
  WeiLevoyOptions o;
  o.width = o.height = tsvq ? 512 : 64;
  o.search = tsvq ? NeighborhoodSearch::Tsvq : NeighborhoodSearch::Exhaustive;
  cv::Mat ex;
  cv::resize(exemplar(), ex, cv::Size(128, 128), 0, 0, cv::INTER_AREA);
  const double terms = estimateWeiLevoyWork(ex.size(), o).distanceTerms;
  double seconds = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(synthesizeWeiLevoy(ex, {}, o));
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  state.counters["ns_per_term"] = 1e9 * seconds / (terms * double(state.iterations()));
}
BENCHMARK(BM_WeiLevoyCostCalibration)->Arg(0)->Arg(1)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace

SKINGRAPH_BENCHMARK_MAIN()
