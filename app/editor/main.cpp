// skingraph: the node editor. Opens the default full-face graph unless a
// graph file is given; `--screenshot` cooks, saves the window and exits.
#include <algorithm>
#include <iostream>

#include <QApplication>

#include "BuiltinNodes.h"
#include "EditorApp.h"
#include "EditorModel.h"
#include "GraphScene.h"
#include "GraphView.h"
#include "ImageViewer.h"
#include "MainWindow.h"
#include "PreviewWidget.h"
#include "ProcessResources.h"
#include "graph_runtime/InstallLayout.h"
#include "graph_runtime/Version.h"

namespace {

// The window, its model and its cook threads live only in here.
int runEditor(QApplication& app, const skg::EditorCommandLine& cl) {
  skg::NodeRegistry registry;
  skg::registerBuiltinNodes(registry);
  skg::EditorOptions options;
  options.presetDir = skg::shippedPresetDir();
  options.offerRecovery = cl.screenshot.empty();
  options.batch = !cl.screenshot.empty();
  if (const char* mb = std::getenv("SKINGRAPH_CACHE_MB")) options.cacheBytes = std::size_t(std::atoll(mb)) << 20;
  skg::MainWindow window(registry, options);
  const std::filesystem::path graph = cl.graph.empty() ? options.presetDir / "full_face.json" : cl.graph;
  window.show();
  if (!window.openFile(graph)) {
    if (!cl.screenshot.empty()) return 1;
  }
  if (!cl.select.empty()) {
    if (!window.model().graph().hasNode(cl.select)) {
      std::cerr << "skingraph: --select: no node '" << cl.select << "' in " << graph << "\n";
      if (!cl.screenshot.empty()) return 2;
    }
    window.scene().selectNodes({cl.select});
  }
  if (!cl.compare.empty()) {
    const std::size_t dot = cl.compare.find('.');
    const std::string node = cl.compare.substr(0, dot), port = dot == std::string::npos ? "" : cl.compare.substr(dot + 1);
    int index = -1;
    if (window.model().graph().hasNode(node)) {
      const auto& outs = window.model().graph().node(node).type->outputs;
      for (std::size_t o = 0; o < outs.size(); ++o)
        if (port.empty() ? o == 0 : outs[o].name == port) index = int(o);
    }
    if (index < 0) {
      std::cerr << "skingraph: --compare: no output '" << cl.compare << "' in " << graph << "\n";
      if (!cl.screenshot.empty()) return 2;
    } else {
      window.viewer().setCompare(node, index);
    }
  }
  if (!cl.lighting.empty()) {
    const auto& names = skg::lightingPresetNames();
    if (std::find(names.begin(), names.end(), cl.lighting) != names.end() && cl.lighting != "file")
      window.preview().setLighting(skg::lightingPresetFromName(cl.lighting));
    else
      window.preview().setEnvironmentFile(cl.lighting);
  }
  if (!cl.background.empty())
    window.preview().setBackground(cl.background == "grey"          ? skg::PreviewWidget::Background::Grey
                                   : cl.background == "environment" ? skg::PreviewWidget::Background::Environment
                                                                    : skg::PreviewWidget::Background::Dark);
  if (!cl.screenshot.empty()) {
    // The picture is written whatever happened (it shows the errors, or how
    // far the cook got); the exit code says whether it is the finished graph.
    const bool cooked = skg::waitUntilCooked(window, cl.timeoutSeconds);
    window.view().frameAll();
    if (!skg::saveWindowScreenshot(window, cl.screenshot)) return 1;
    if (!cooked) {
      std::cerr << "skingraph: the graph did not finish cooking within " << cl.timeoutSeconds << " s; " << cl.screenshot
                << " shows it unfinished\n";
      return 3;
    }
    const auto failed = skg::nodesInError(window);
    for (const auto& [id, why] : failed) std::cerr << "skingraph: node '" << id << "' failed: " << why << "\n";
    // An environment file that could not be used: the picture has other lighting than asked for.
    if (!window.preview().environmentError().empty()) {
      std::cerr << "skingraph: --lighting: " << window.preview().environmentError() << "\n";
      return 1;
    }
    return failed.empty() ? 0 : 1;
  }
  return app.exec();
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  skg::EditorCommandLine cl;
  try {
    cl = skg::parseEditorCommandLine(args);
  } catch (const std::invalid_argument& e) {
    std::cerr << "skingraph: " << e.what() << "\n\n" << skg::editorUsage();
    return 2;
  }
  if (cl.help) {
    std::cout << skg::editorUsage();
    return 0;
  }
  if (cl.version) {
    std::cout << "skingraph " << skg::skingraphVersionLine() << "\n";
    return 0;
  }
  skg::prepareEditorProcess();
  QApplication app(argc, argv);
  QApplication::setApplicationName("SkinGraph");
  QApplication::setApplicationVersion(QString::fromStdString(skg::skingraphVersionLine()));
  const int code = runEditor(app, cl);
  // The window and its cook threads are gone: stop the GL session and
  // OpenEXR's workers before static teardown (nodes/ProcessResources.h).
  skg::releaseProcessResources();
  return code;
}
