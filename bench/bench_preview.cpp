// The preview on this machine's llvmpipe, headless (EGL or OSMesa, whichever
// createHeadlessContext picks; SKINGRAPH_GL_BACKEND forces one):
//   1280x720, 4096x2048 normal map, 15k-vertex head, pixel specular >= 60 fps;
//   640x480 >= 120 fps; uploading the normal map <= 0.5 s; BRDF edit to next frame <= 20 ms;
//   with image-based lighting on (studio environment, no lights), the editor dock's default
//   size (448x369 in a 1600x950 window) >= 30 fps; a BRDF edit's next frame there costs the frame
//   and the two tables' rebuild (pixel lobes, lobe albedo), not a new prefilter.
// Frames are drawn to the display format (RGBA8, sRGB in the shader), 1 sample,
// and finished (glFinish), as an interactive frame; fps = 1 / time.
#include "BenchMain.h"
#include "mesh/DefaultHead.h"
#include "mesh/TangentBake.h"
#include "preview/HeadlessContext.h"
#include "preview/EnvironmentLighting.h"
#include "preview/EnvironmentPresets.h"
#include "preview/LobeTable.h"
#include "preview/PreviewRenderer.h"
#include "synthesis/PatchSynthesis.h"
#include "capture/VirtualMold.h"

using namespace skg;

namespace {

struct Scene {
  std::unique_ptr<HeadlessContext> ctx = createHeadlessContext();
  std::unique_ptr<PreviewRenderer> renderer;
  cv::Mat normals;
  Scene() {
    renderer = std::make_unique<PreviewRenderer>(ctx->procLoader());
    HeadOptions ho;
    ho.targetVertices = std::getenv("SKG_BENCH_HEAD_VERTICES") ? std::strtoul(std::getenv("SKG_BENCH_HEAD_VERTICES"), nullptr, 10) : 24000;
    const MeshData head = makeDefaultHead(ho);
    renderer->setMesh(head, bakePaperFrames(head));
    MoldOptions mo;
    mo.size = 256;
    PatchSynthesisOptions po;
    po.width = 4096;
    po.height = 2048;
    normals = synthesizePatches(normalsFromHeight(moldHeight(mo)), {}, po);
    renderer->setNormalMap(normals);
    renderer->setAlbedo(makeHeadAlbedo(2048, 1024, 1));
    cv::Mat studio = studioEnvironment(512);
    normaliseEnvironment(studio);
    renderer->setEnvironment(prefilterEnvironment(studio, 64));
  }
};

Scene& scene() {
  static Scene s;
  return s;
}

PreviewSettings frame(int w, int h) {
  PreviewSettings s;
  s.width = w;
  s.height = h;
  s.samples = 1;
  s.output = PreviewOutput::Display;
  s.specular = SpecularMode::Pixel;
  return s;
}

void BM_Frame1280x720(benchmark::State& state) {
  const PreviewSettings s = frame(1280, 720);
  scene().renderer->renderFrame(s);
  for (auto _ : state) scene().renderer->renderFrame(s);
  state.counters["fps"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Frame1280x720)->Unit(benchmark::kMillisecond)->UseRealTime();

// The frames above with specular anti-aliasing (the default) off: plain
// mip-mapped normals, the 2D lobe table, Lambert's clamped cosine.
void BM_FrameWithoutSpecularAntialiasing(benchmark::State& state) {
  PreviewSettings s = frame(int(state.range(0)), int(state.range(1)));
  s.specularAntialiasing = false;
  scene().renderer->renderFrame(s);
  for (auto _ : state) scene().renderer->renderFrame(s);
  state.counters["fps"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FrameWithoutSpecularAntialiasing)->Args({1280, 720})->Args({640, 480})->Unit(benchmark::kMillisecond)->UseRealTime();

// The same frame with pre-integrated scattering (SkinScattering.h), with and
// without the softened diffuse normal (a second normal-map fetch).
void BM_Frame1280x720Scattering(benchmark::State& state) {
  PreviewSettings s = frame(1280, 720);
  s.scattering = true;
  s.softenDiffuse = state.range(0) != 0;
  scene().renderer->renderFrame(s);
  for (auto _ : state) scene().renderer->renderFrame(s);
  state.counters["fps"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(s.softenDiffuse ? "softened diffuse" : "one normal fetch");
}
BENCHMARK(BM_Frame1280x720Scattering)->DenseRange(0, 1)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Frame640x480(benchmark::State& state) {
  const PreviewSettings s = frame(640, 480);
  scene().renderer->renderFrame(s);
  for (auto _ : state) scene().renderer->renderFrame(s);
  state.counters["fps"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Frame640x480)->Unit(benchmark::kMillisecond)->UseRealTime();

// Where a 640x480 frame's time goes: the same frame without each part.
void BM_Frame640x480Without(benchmark::State& state) {
  PreviewSettings s = frame(640, 480);
  const int part = int(state.range(0));
  if (part == 0) s.fineStructure = false;          // no normal-map fetch
  if (part == 1) s.specular = SpecularMode::Vertex; // no per-pixel Lafortune
  if (part == 2) s.toneMap = false;                 // no ACES
  if (part == 3) s.output = PreviewOutput::Linear;  // no sRGB encode (half-float target)
  scene().renderer->renderFrame(s);
  for (auto _ : state) scene().renderer->renderFrame(s);
  static const char* names[] = {"fine_structure", "pixel_specular", "tone_map", "srgb_encode"};
  state.SetLabel(std::string("without ") + names[part]);
}
BENCHMARK(BM_Frame640x480Without)->DenseRange(0, 3)->Unit(benchmark::kMillisecond)->UseRealTime();

// What a frame costs whatever its size (vertex work, triangle setup, blit,
// finish): the floor under the per-pixel cost.
void BM_Frame64x64(benchmark::State& state) {
  const PreviewSettings s = frame(64, 64);
  scene().renderer->renderFrame(s);
  for (auto _ : state) scene().renderer->renderFrame(s);
}
BENCHMARK(BM_Frame64x64)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_UploadNormalMap4096x2048(benchmark::State& state) {
  for (auto _ : state) {
    scene().renderer->setNormalMap(scene().normals);
    scene().renderer->renderFrame(frame(64, 64));  // the upload is done when a frame using it is
  }
}
BENCHMARK(BM_UploadNormalMap4096x2048)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_BrdfEditToNextFrame(benchmark::State& state) {
  PreviewSettings s = frame(1280, 720);
  float n = 40.0f;
  for (auto _ : state) {
    // An edit: new uniforms and the pixel lobes' table rebuilt; the mesh and maps are not re-uploaded.
    s.brdf.lobes[2].n = glm::vec3(n += 0.5f);
    scene().renderer->renderFrame(s);
  }
}
BENCHMARK(BM_BrdfEditToNextFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

// Image-based lighting as the editor's preset shows it: the environment
// instead of the lights, at the 3D dock's default size and at 640x480.
PreviewSettings environmentFrame(int w, int h) {
  PreviewSettings s = frame(w, h);
  s.lights.clear();
  s.environment.enabled = true;
  return s;
}

// Third argument: 0 the node's light and no environment (the comparison), 1 the environment
// with the flat background, 2 the environment behind the head too.
void BM_EnvironmentFrame(benchmark::State& state) {
  const int w = int(state.range(0)), h = int(state.range(1)), mode = int(state.range(2));
  PreviewSettings s = mode == 0 ? frame(w, h) : environmentFrame(w, h);
  s.environment.background = mode == 2;
  scene().renderer->renderFrame(s);
  for (auto _ : state) scene().renderer->renderFrame(s);
  state.counters["fps"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
  static const char* labels[] = {"one light, no environment", "environment, flat background", "environment, environment background"};
  state.SetLabel(labels[mode]);
}
BENCHMARK(BM_EnvironmentFrame)
    ->Args({448, 369, 0})->Args({448, 369, 1})->Args({448, 369, 2})->Args({640, 480, 0})->Args({640, 480, 1})
    ->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_EnvironmentBrdfEditToNextFrame(benchmark::State& state) {
  PreviewSettings s = environmentFrame(448, 369);
  float n = 40.0f;
  for (auto _ : state) {
    // Both tables (pixel lobes, lobe albedo) rebuilt; the environment is not prefiltered again.
    s.brdf.lobes[2].n = glm::vec3(n += 0.5f);
    scene().renderer->renderFrame(s);
  }
}
BENCHMARK(BM_EnvironmentBrdfEditToNextFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

// Preparing an environment once (what a preset or file change costs, off the UI thread).
void BM_PrefilterEnvironment(benchmark::State& state) {
  cv::Mat studio = studioEnvironment(512);
  normaliseEnvironment(studio);
  for (auto _ : state) benchmark::DoNotOptimize(prefilterEnvironment(studio, 64));
}
BENCHMARK(BM_PrefilterEnvironment)->Unit(benchmark::kMillisecond)->UseRealTime();

// The environment's lobe albedo: 1 layer, and the 16 the preview builds
// (EnvironmentPass; the lobes seen through the normal map's spread).
void BM_TabulateLobeAlbedo(benchmark::State& state) {
  const LafortuneBrdf skin = LafortuneBrdf::measuredSkin();
  for (auto _ : state) benchmark::DoNotOptimize(tabulateLobeAlbedo(skin, 32, int(state.range(0))));
}
BENCHMARK(BM_TabulateLobeAlbedo)->Arg(1)->Arg(16)->Unit(benchmark::kMillisecond)->UseRealTime();

// The table alone (LobeTable.h), on the CPU's two cores.
void BM_TabulateLobes256(benchmark::State& state) {
  const LafortuneBrdf skin = LafortuneBrdf::measuredSkin();
  for (auto _ : state) benchmark::DoNotOptimize(tabulateLobes(skin, 256));
}
BENCHMARK(BM_TabulateLobes256)->Unit(benchmark::kMillisecond)->UseRealTime();

// With the specular anti-aliasing's variance layers (each a convolution about the mirror direction).
void BM_TabulateLobes256Layered(benchmark::State& state) {
  const LafortuneBrdf skin = LafortuneBrdf::measuredSkin();
  for (auto _ : state) benchmark::DoNotOptimize(tabulateLobes(skin, 256, kLobeTableLayers));
}
BENCHMARK(BM_TabulateLobes256Layered)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

SKINGRAPH_BENCHMARK_MAIN()
