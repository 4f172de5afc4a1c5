// Map operations at the face map's size: HeightFromNormals (target <= 2 s at
// 4096 x 2048) and TangentSpaceBake of the default head.
#include "BenchMain.h"
#include "capture/VirtualMold.h"
#include "export/TangentSpaceBake.h"
#include "maps/HeightFromNormals.h"
#include "mesh/DefaultHead.h"
#include "mesh/TangentBake.h"

using namespace skg;

namespace {

// A 4096 x 2048 normal map of real skin relief: a 1024 cheek mold tiled.
const cv::Mat& faceSizedNormals() {
  static const cv::Mat n = [] {
    MoldOptions o;
    o.size = 1024;
    cv::Mat tile = normalsFromHeight(moldHeight(o)), out;
    cv::repeat(tile, 2, 4, out);
    return out;
  }();
  return n;
}

void BM_HeightFromNormals4096x2048(benchmark::State& state) {
  const cv::Mat& n = faceSizedNormals();
  for (auto _ : state) benchmark::DoNotOptimize(heightFromNormals(n, {}, {}).heightMm.data);
}
BENCHMARK(BM_HeightFromNormals4096x2048)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

void BM_TangentSpaceBakeDefaultHead4096x2048(benchmark::State& state) {
  const MeshData head = makeDefaultHead();
  const TangentFramesData paper = bakePaperFrames(head);
  const TangentMesh mikk = withMikkTSpaceTangents(head);
  const cv::Mat& n = faceSizedNormals();
  for (auto _ : state) benchmark::DoNotOptimize(bakeTangentSpaceNormals(mikk, paper, n, {}).normals.data);
}
BENCHMARK(BM_TangentSpaceBakeDefaultHead4096x2048)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace

SKINGRAPH_BENCHMARK_MAIN()
