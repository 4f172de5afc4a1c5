// The editor's interactive figures. Needs a display with GL (the 3D preview
// is a QOpenGLWidget): run as
//   xvfb-run -a -s "-screen 0 1920x1080x24" build/bench/bench_editor
// - a 500-node graph panned and zoomed: the time of one repaint of the view;
// - opening the default graph: the time until the 3D preview shows the head.
#include <benchmark/benchmark.h>

#include <QApplication>
#include <QElapsedTimer>
#include <QThread>

#include "BuiltinNodes.h"
#include "CookScheduler.h"
#include "EditorApp.h"
#include "EditorModel.h"
#include "GraphScene.h"
#include "GraphView.h"
#include "MainWindow.h"
#include "NodePalette.h"
#include "PreviewWidget.h"
#include "ThreadMailbox.h"
#include "graph_runtime/Memory.h"

namespace {

const skg::NodeRegistry& registry() {
  static const skg::NodeRegistry r = [] {
    skg::NodeRegistry reg;
    skg::registerBuiltinNodes(reg);
    return reg;
  }();
  return r;
}

// 125 capture chains (VirtualMold -> PhotometricStereo -> Flatten -> Synthesize) in a grid: 500 nodes, 375 links.
skg::Graph fiveHundredNodes() {
  skg::Graph g(registry());
  for (int c = 0; c < 125; ++c) {
    const std::string s = std::to_string(c);
    const double x0 = (c % 5) * 960.0, y0 = (c / 5) * 200.0;
    const char* types[] = {"VirtualMold", "PhotometricStereo", "Flatten", "Synthesize"};
    const std::string ids[] = {"mold" + s, "ps" + s, "flat" + s, "grow" + s};
    for (int i = 0; i < 4; ++i) {
      g.addNode(types[i], ids[i]);
      g.setUi(ids[i], {{"x", x0 + i * 230.0}, {"y", y0}});
    }
    g.connect(ids[0] + ".photos", ids[1] + ".photos");
    g.connect(ids[1] + ".normals", ids[2] + ".normals");
    g.connect(ids[2] + ".normals", ids[3] + ".exemplar");
  }
  return g;
}

struct ViewFixture {
  skg::EditorModel model{registry()};
  skg::CookScheduler scheduler{model, std::size_t(256) << 20};
  skg::GraphScene scene{model, scheduler};
  skg::NodePalette palette{registry(), nullptr};
  skg::GraphView view{&scene, &palette};
  ViewFixture() {
    model.reset(fiveHundredNodes(), {});
    view.resize(1280, 800);
    view.show();
    QApplication::processEvents();
  }
};

void repaint(skg::GraphView& v) {
  v.viewport()->repaint();
  v.minimap()->repaint();
}

// The whole graph in view (every node and link drawn): the worst case.
void BM_PanFrame500Nodes_All(benchmark::State& state) {
  ViewFixture f;
  f.view.frameAll();
  int i = 0;
  for (auto _ : state) {
    ++i;
    f.view.translate(i % 2 ? 7 : -7, 3 * ((i % 4) - 1.5));
    repaint(f.view);
  }
}
BENCHMARK(BM_PanFrame500Nodes_All)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// Working zoom (1:1), a few dozen nodes on screen.
void BM_PanFrame500Nodes_Working(benchmark::State& state) {
  ViewFixture f;
  f.view.setTransform(QTransform());
  f.view.centerOn(1000, 1000);
  int i = 0;
  for (auto _ : state) {
    f.view.translate((i++ % 2) ? 9 : -9, 4);
    repaint(f.view);
  }
}
BENCHMARK(BM_PanFrame500Nodes_Working)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_ZoomFrame500Nodes(benchmark::State& state) {
  ViewFixture f;
  f.view.frameAll();
  f.view.zoomBy(4.0, QPointF(640, 400));
  int i = 0;
  for (auto _ : state) {
    f.view.zoomBy((i++ / 10) % 2 ? 1.05 : 1 / 1.05, QPointF(640, 400));
    repaint(f.view);
  }
}
BENCHMARK(BM_ZoomFrame500Nodes)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// From opening presets/full_face.json to the preview's milestones: the head
// (mesh, frames, albedo), the face map as a quarter-resolution proxy, the full face map.
void openDefaultGraphUntil(benchmark::State& state, int milestone) {
  for (auto _ : state) {
    skg::EditorOptions o;
    o.presetDir = SKINGRAPH_PRESETS;
    o.offerRecovery = false;
    QElapsedTimer t;
    t.start();
    skg::MainWindow w(registry(), o);
    w.show();
    w.openFile(o.presetDir / "full_face.json");
    auto reached = [&] {
      if (milestone == 0) return w.preview().hasHead();
      if (!w.preview().hasNormalMap()) return false;
      return milestone == 1 || !w.scheduler().isProxy("spline");
    };
    while (!reached()) {
      QApplication::processEvents(QEventLoop::AllEvents, 5);
      if (t.elapsed() > 180000) {
        state.SkipWithError("milestone not reached within 180 s");
        break;
      }
    }
    state.SetIterationTime(t.elapsed() / 1000.0);
  }
}
void BM_OpenDefaultGraphToFirstPreview(benchmark::State& state) { openDefaultGraphUntil(state, 0); }
void BM_OpenDefaultGraphToProxyFaceMap(benchmark::State& state) { openDefaultGraphUntil(state, 1); }
void BM_OpenDefaultGraphToFullFaceMap(benchmark::State& state) { openDefaultGraphUntil(state, 2); }
// From an edit to one region's mold (its seed, as the inspector sets it) to
// the first frame drawn with the new face map: as the quarter-resolution
// proxy (proxy_ms) and at full resolution (full_ms). The graph is opened
// and cooked in full first (every thumbnail too, the scheduler idle), so the
// edit meets warm caches as an artist's does.
void BM_EditOneRegionToPreview(benchmark::State& state) {
  for (auto _ : state) {
    skg::EditorOptions o;
    o.presetDir = SKINGRAPH_PRESETS;
    o.offerRecovery = false;
    skg::MainWindow w(registry(), o);
    w.show();
    w.openFile(o.presetDir / "full_face.json");
    QElapsedTimer t;
    t.start();
    auto waitFor = [&](auto done) {
      while (!done()) {
        QApplication::processEvents(QEventLoop::AllEvents, 5);
        if (t.elapsed() > 180000) return false;
      }
      return true;
    };
    // Settled as an artist finds it: the full map shown, no cook running and every thumbnail picture drawn.
    if (!waitFor([&] { return w.preview().hasNormalMap() && !w.scheduler().isProxy("spline") && !w.scheduler().busy() && !skg::threadPoolBusy(); })) {
      state.SkipWithError("the full face map never arrived");
      break;
    }
    const skg::Value* before = w.preview().shownNormalMap();
    w.model().setParam("mold_nose", "seed", skg::ParamValue(std::int64_t(4242)));
    t.restart();
    double proxyMs = -1, fullMs = -1;
    const skg::Value* proxy = nullptr;
    int frames = w.preview().framesDrawn();
    const bool ok = waitFor([&] {
      const skg::Value* shown = w.preview().shownNormalMap();
      if (shown != before && w.preview().framesDrawn() > frames) {
        if (w.scheduler().isProxy("spline")) {
          if (proxyMs < 0) proxyMs = t.elapsed(), proxy = shown, frames = w.preview().framesDrawn();
        } else if (shown != proxy) {
          fullMs = t.elapsed();
        }
      }
      return fullMs >= 0;
    });
    if (!ok) {
      state.SkipWithError("the edited face map never reached the preview");
      break;
    }
    state.SetIterationTime(fullMs / 1000.0);
    state.counters["proxy_ms"] = proxyMs;
    state.counters["full_ms"] = fullMs;
  }
}
BENCHMARK(BM_EditOneRegionToPreview)->Unit(benchmark::kMillisecond)->UseManualTime()->Iterations(1);

BENCHMARK(BM_OpenDefaultGraphToFirstPreview)->Unit(benchmark::kMillisecond)->UseManualTime()->Iterations(1);
BENCHMARK(BM_OpenDefaultGraphToProxyFaceMap)->Unit(benchmark::kMillisecond)->UseManualTime()->Iterations(1);
BENCHMARK(BM_OpenDefaultGraphToFullFaceMap)->Unit(benchmark::kMillisecond)->UseManualTime()->Iterations(1);

}  // namespace

int main(int argc, char** argv) {
  skg::prepareEditorProcess();
  QApplication app(argc, argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
