// Capture kernels at production size: 8 lights x 2048^2 float32.
//   least squares <= 25 ms, robust <= 0.5 s, Flatten (block 50) <= 40 ms, on 2 cores;
// robust with 96 lights at DiLiGenT size (its cat, ../shared/data) <= 5 s;
// and the default face's 512^2 molds.
#include "BenchMain.h"

#include "capture/Flatten.h"
#include "capture/LightRig.h"
#include "capture/PhotoSetLoader.h"
#include "capture/PhotometricStereo.h"
#include "capture/VirtualMold.h"

using namespace skg;

namespace {

const int kSide = 2048;

// A 256^2 virtual mold tiled to 2048^2: realistic values, quick to make.
const PhotoSetValue& photos() {
  static const PhotoSetValue set = [] {
    MoldOptions o;
    o.size = 256;
    o.region = SkinRegion::Nose;
    const cv::Mat h = moldHeight(o);
    const cv::Mat n = normalsFromHeight(h);
    MoldLighting l;
    l.directions = turntableDirections(TurntableRig{});
    l.specular = 0.3;
    l.castShadows = true;
    std::vector<cv::Mat> images;
    std::vector<PhotoLight> lights;
    const auto small = photographMold(h, n, l);
    for (std::size_t i = 0; i < small.size(); ++i) {
      cv::Mat big;
      cv::repeat(small[i], kSide / 256, kSide / 256, big);
      images.push_back(big);
      lights.push_back(PhotoLight{l.directions[i], glm::vec3(1), false, {}, ""});
    }
    return PhotoSetValue(images, lights);
  }();
  return set;
}

void BM_LeastSquares8x2048(benchmark::State& state) {
  const PhotoSetValue& p = photos();
  for (auto _ : state) benchmark::DoNotOptimize(solveLeastSquares(p));
}
BENCHMARK(BM_LeastSquares8x2048)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Robust8x2048(benchmark::State& state) {
  const PhotoSetValue& p = photos();
  for (auto _ : state) benchmark::DoNotOptimize(solveRobust(p));
}
BENCHMARK(BM_Robust8x2048)->Unit(benchmark::kMillisecond)->UseRealTime();

// The calibration's share of the robust solve: the same with gamma given.
void BM_Robust8x2048FixedFalloff(benchmark::State& state) {
  const PhotoSetValue& p = photos();
  RobustOptions o;
  o.falloffExponent = 1.2;
  for (auto _ : state) benchmark::DoNotOptimize(solveRobust(p, o));
}
BENCHMARK(BM_Robust8x2048FixedFalloff)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Robust96Diligent(benchmark::State& state) {
  const std::filesystem::path dir = std::filesystem::path(SKINGRAPH_SHARED_DATA) / "diligent" / "catPNG";
  if (!std::filesystem::is_directory(dir)) {
    state.SkipWithError(("no DiLiGenT at " + dir.string()).c_str());
    return;
  }
  static const auto p = loadPhotoSet(dir, PhotoSetOptions{});
  for (auto _ : state) benchmark::DoNotOptimize(solveRobust(*p));
}
BENCHMARK(BM_Robust96Diligent)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Flatten2048Block50(benchmark::State& state) {
  static const cv::Mat normals = solveLeastSquares(photos()).normals;
  for (auto _ : state) benchmark::DoNotOptimize(flattenNormals(normals, {}, 50));
}
BENCHMARK(BM_Flatten2048Block50)->Unit(benchmark::kMillisecond)->UseRealTime();

// The default face's molds: 512^2, one per region (their height fields are
// the cost; the photographs without shadows are a few milliseconds).
void BM_VirtualMold512(benchmark::State& state) {
  MoldOptions o;
  o.size = 512;
  o.region = static_cast<SkinRegion>(state.range(0));
  o.curvatureDeg = 15;
  for (auto _ : state) benchmark::DoNotOptimize(moldHeight(o));
}
BENCHMARK(BM_VirtualMold512)->DenseRange(0, 3)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

SKINGRAPH_BENCHMARK_MAIN()
