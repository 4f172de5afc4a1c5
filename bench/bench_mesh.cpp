// TangentBake of a 15k-vertex head-sized mesh (target <= 5 ms), both bases.
#include <cmath>

#include "BenchMain.h"
#include "mesh/TangentBake.h"

using namespace skg;

namespace {

// A 160 x 95 latitude-longitude sphere: 15,456 vertices, 30,400 triangles,
// with a UV seam, like a head scan's.
const MeshData& mesh15k() {
  static const MeshData m = [] {
    MeshData d;
    const int cols = 160, rows = 95;
    for (int j = 0; j <= rows; ++j)
      for (int i = 0; i <= cols; ++i) {
        const float u = float(i) / cols, v = float(j) / rows, t = 3.14159265f * (1 - v), p = 6.2831853f * u;
        const glm::vec3 pos(std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t));
        d.positions.push_back(pos);
        d.normals.push_back(pos);
        d.uvs.emplace_back(u, v);
      }
    for (int j = 0; j < rows; ++j)
      for (int i = 0; i < cols; ++i) {
        const unsigned a = j * (cols + 1) + i, b = a + cols + 1;
        d.triangles.emplace_back(a, a + 1, b + 1);
        d.triangles.emplace_back(a, b + 1, b);
      }
    return d;
  }();
  return m;
}

void BM_TangentBakePaper15k(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(bakePaperFrames(mesh15k()));
  state.counters["vertices"] = static_cast<double>(mesh15k().positions.size());
}
BENCHMARK(BM_TangentBakePaper15k)->Unit(benchmark::kMillisecond);

void BM_TangentBakeStandard15k(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(bakeStandardFrames(mesh15k()));
}
BENCHMARK(BM_TangentBakeStandard15k)->Unit(benchmark::kMillisecond);

}  // namespace

SKINGRAPH_BENCHMARK_MAIN()
