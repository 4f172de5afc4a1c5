// TangentBake of a 15k-vertex head-sized mesh (target <= 5 ms), both bases;
// building the default head (meshing its field, the conformal atlas).
#include <cmath>

#include "BenchMain.h"
#include "mesh/DefaultHead.h"
#include "mesh/HeadShape.h"
#include "mesh/SurfaceNets.h"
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

// The whole default head: each iteration at a scale of its own, so that the
// per-process cache of built heads never answers.
void BM_DefaultHeadBuild(benchmark::State& state) {
  static HeadOptions o;  // across repetitions too
  std::size_t vertices = 0;
  for (auto _ : state) {
    o.scale += 1e-4f;
    vertices = makeDefaultHead(o).positions.size();
  }
  state.counters["vertices"] = static_cast<double>(vertices);
}
BENCHMARK(BM_DefaultHeadBuild)->Unit(benchmark::kMillisecond);

// Its surface alone: surface nets over the head's field at 2.3 mm.
void BM_DefaultHeadSurfaceNets(benchmark::State& state) {
  SurfaceNetOptions o;
  headBounds(o.lo, o.hi);
  o.cell = 0.0023;
  for (auto _ : state) benchmark::DoNotOptimize(meshImplicitSurface(headDistance, o));
}
BENCHMARK(BM_DefaultHeadSurfaceNets)->Unit(benchmark::kMillisecond);

}  // namespace

SKINGRAPH_BENCHMARK_MAIN()
