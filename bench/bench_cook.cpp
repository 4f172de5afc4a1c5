// skingraph-cook's pipeline figures (issue #15), cooked in-process through the
// same runCook() the binary calls, on presets/full_face.json.
//
//   bench_cook --benchmark_filter=DiskCache       store and load of one 4096x2048 normal map entry
//   bench_cook --benchmark_filter=ColdCook        a cold cook without and with --cache-dir (target <= 1.15x)
//   bench_cook --benchmark_filter=UnchangedRecook re-cook with a warm --cache-dir, in-process and as the
//                                                 skingraph-cook process a pipeline runs (target <= 0.5 s)
//   bench_cook --benchmark_filter=Wedge           4 default-face variants at proxy 0.5: sequential cooks,
//                                                 --dispatch local and --dispatch slurm (a local cluster)
#include "BenchMain.h"

#include <unistd.h>

#include <sstream>

#include "CookCommandLine.h"
#include "CookRunner.h"
#include "graph_runtime/Runtime.h"
#include "nodes/BuiltinNodes.h"

using namespace skg;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("skingraph-bench-cook-" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

CachedResult faceSizedEntry() {
  cv::Mat n(2048, 4096, CV_32FC3, cv::Scalar(0.1f, 0.2f, 0.97f));
  cv::Mat mask(2048, 4096, CV_8UC1, cv::Scalar(255));
  CachedResult r;
  r.outputs.push_back(std::make_shared<NormalMapValue>(n, mask));
  return r;
}

void BM_DiskCacheStore(benchmark::State& state) {
  const CachedResult r = faceSizedEntry();
  DiskCache disk(scratch("store"));
  int i = 0;
  for (auto _ : state) {
    Hasher h;
    h.append(static_cast<std::uint64_t>(i++));
    disk.store(h.finish(), r);
  }
  state.SetBytesProcessed(state.iterations() * std::int64_t(r.bytes()));
  fs::remove_all(disk.dir());
}

void BM_DiskCacheLoad(benchmark::State& state) {
  const CachedResult r = faceSizedEntry();
  DiskCache disk(scratch("load"));
  disk.store(Hash128{}, r);
  for (auto _ : state) benchmark::DoNotOptimize(disk.load(Hash128{}));
  state.SetBytesProcessed(state.iterations() * std::int64_t(r.bytes()));
  fs::remove_all(disk.dir());
}

int cook(const std::vector<std::string>& extra) {
  static NodeRegistry registry = [] {
    NodeRegistry r;
    registerBuiltinNodes(r);
    return r;
  }();
  std::vector<std::string> args{SKINGRAPH_PRESETS "/full_face.json", "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  std::ostringstream out, err;
  const int code = runCook(parseCookCommandLine(args), registry, out, err);
  if (code != 0) throw std::runtime_error("cook failed: " + err.str());
  return code;
}

// arg 0: without --cache-dir, arg 1: with a fresh (empty) one each time.
void BM_ColdCook(benchmark::State& state) {
  const bool withCache = state.range(0) != 0;
  for (auto _ : state) {
    state.PauseTiming();
    const fs::path out = scratch("cold-out"), cache = scratch("cold-cache");
    state.ResumeTiming();
    std::vector<std::string> args{"--output-dir", out.string()};
    if (withCache) args.insert(args.end(), {"--cache-dir", cache.string()});
    cook(args);
  }
  state.SetLabel(withCache ? "with --cache-dir" : "without --cache-dir");
}

void BM_UnchangedRecook(benchmark::State& state) {
  const fs::path out = scratch("warm-out"), cache = scratch("warm-cache");
  const std::vector<std::string> args{"--output-dir", out.string(), "--cache-dir", cache.string()};
  cook(args);  // warms the cache and writes the files
  for (auto _ : state) cook(args);
}

// The figure a pipeline sees: the skingraph-cook process, start to exit.
void BM_UnchangedRecookProcess(benchmark::State& state) {
  const fs::path out = scratch("warm-process-out"), cache = scratch("warm-process-cache");
  const std::string command = std::string(SKINGRAPH_COOK) + " " SKINGRAPH_PRESETS "/full_face.json --quiet --output-dir " +
                              out.string() + " --cache-dir " + cache.string();
  if (std::system(command.c_str()) != 0) throw std::runtime_error("cook failed: " + command);
  for (auto _ : state)
    if (std::system(command.c_str()) != 0) throw std::runtime_error("re-cook failed: " + command);
}

// A wedge of 4 default-face variants (the nose's seed) at proxy 0.5: four
// plain cooks one after another, then the farm plan (a common job, a 4-task
// array) through local processes and through Slurm on this machine.
const char* const kSeeds[] = {"8", "11", "12", "13"};

std::string cookLine(const std::string& args) {
  return std::string(SKINGRAPH_COOK) + " " SKINGRAPH_PRESETS "/full_face.json --quiet --proxy 0.5 " + args + " > /dev/null";
}

void run(const std::string& command) {
  if (std::system(command.c_str()) != 0) throw std::runtime_error("failed: " + command);
}

void BM_WedgeSequential(benchmark::State& state) {
  for (auto _ : state) {
    state.PauseTiming();
    const fs::path out = scratch("wedge-seq");
    state.ResumeTiming();
    for (const char* seed : kSeeds)
      run(cookLine("--set grow_nose.seed=" + std::string(seed) + " --output-dir " + (out / seed).string()));
  }
}

void BM_WedgeDispatch(benchmark::State& state) {
  const bool slurm = state.range(0) != 0;
  const fs::path cluster = scratch("cluster");
  if (slurm) {
    const std::string start = "bash " SKINGRAPH_SOURCE "/scripts/slurm-local.sh start " + cluster.string() + " > /dev/null";
    const int rc = std::system(start.c_str());
    if (rc != 0) {
      state.SkipWithError("no local Slurm cluster (scripts/slurm-local.sh: slurm-wlm and munge)");
      return;
    }
    ::setenv("SLURM_CONF", (cluster / "slurm.conf").c_str(), 1);
  }
  for (auto _ : state) {
    state.PauseTiming();
    const fs::path out = scratch("wedge-farm");
    state.ResumeTiming();
    run(cookLine(std::string("--dispatch ") + (slurm ? "slurm" : "local") + " --wedge grow_nose.seed=8,11,12,13 --output-dir " +
                 out.string()));
  }
  state.SetLabel(slurm ? "--dispatch slurm" : "--dispatch local");
  if (slurm) {
    std::system(("bash " SKINGRAPH_SOURCE "/scripts/slurm-local.sh stop " + cluster.string()).c_str());
    ::unsetenv("SLURM_CONF");
  }
}

}  // namespace

BENCHMARK(BM_DiskCacheStore)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_DiskCacheLoad)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_ColdCook)->Arg(0)->Arg(1)->Arg(0)->Arg(1)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_UnchangedRecook)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_UnchangedRecookProcess)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_WedgeSequential)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_WedgeDispatch)->Arg(0)->Arg(1)->Unit(benchmark::kSecond)->Iterations(1);

SKINGRAPH_BENCHMARK_MAIN()
