#pragma once
// The main() every SkinGraph benchmark program uses: the same allocator
// tuning as skingraph-cook (graph_runtime/Memory.h), so the figures are
// those of the real program, then Google Benchmark's usual driver.
#include <benchmark/benchmark.h>

#include "graph_runtime/Memory.h"

#define SKINGRAPH_BENCHMARK_MAIN()                                        \
  int main(int argc, char** argv) {                                       \
    skg::tuneAllocatorForLargeImages();                                   \
    benchmark::Initialize(&argc, argv);                                   \
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;     \
    benchmark::RunSpecifiedBenchmarks();                                  \
    benchmark::Shutdown();                                                \
    return 0;                                                             \
  }
