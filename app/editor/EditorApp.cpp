#include "EditorApp.h"

#include <iostream>
#include <stdexcept>

#include <QApplication>
#include <QElapsedTimer>
#include <QSurfaceFormat>
#include <QThread>

#include "CookScheduler.h"
#include "EditorModel.h"
#include "MainWindow.h"
#include "ThreadMailbox.h"
#include "PreviewWidget.h"
#include "graph_runtime/Memory.h"

namespace skg {

void prepareEditorProcess() {
  tuneAllocatorForLargeImages();
  QSurfaceFormat f;
  f.setVersion(3, 3);
  f.setProfile(QSurfaceFormat::CoreProfile);
  f.setDepthBufferSize(24);
  f.setSamples(4);
  QSurfaceFormat::setDefaultFormat(f);
}

std::string editorUsage() {
  return "usage: skingraph [GRAPH.json] [--select NODE] [--compare NODE[.PORT]] [--lighting PRESET|FILE] [--background B]\n"
         "                 [--screenshot FILE.png [--timeout SECONDS]] [--version]\n"
         "  Opens the node editor on GRAPH.json (default: presets/full_face.json).\n"
         "  --screenshot FILE.png  cook until the preview is complete, save the whole window, exit:\n"
         "                         0 all cooked, 1 a node failed (named on stderr; the picture shows it),\n"
         "                         the --lighting file could not be used, or the graph cannot be\n"
         "                         opened, 2 a bad --select or --compare, 3 timed out (the\n"
         "                         picture shows the unfinished graph)\n"
         "  --timeout SECONDS      give up waiting after this long (exit 3; default 600)\n"
         "  --select NODE          select a node at start (the inspector and the 2D viewer show it,\n"
         "                         and the 3D preview shows its map on the head)\n"
         "  --compare NODE[.PORT]  the 2D viewer wipes between the selected node (A) and this output (B;\n"
         "                         default: its first)\n"
         "  --lighting PRESET|FILE the 3D preview's lighting: graph (the LafortuneView's lights), studio,\n"
         "                         overcast, flash, or an equirectangular .exr/.hdr environment file\n"
         "  --background B         the 3D preview's background: dark, grey or environment\n"
         "  --version              print the version and exit (needs no display)\n";
}

EditorCommandLine parseEditorCommandLine(const std::vector<std::string>& args) {
  EditorCommandLine cl;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](const char* what) {
      if (i + 1 >= args.size()) throw std::invalid_argument(a + " needs " + what);
      return args[++i];
    };
    if (a == "-h" || a == "--help") cl.help = true;
    else if (a == "--version") cl.version = true;
    else if (a == "--screenshot") cl.screenshot = value("a file name");
    else if (a == "--select") cl.select = value("a node id");
    else if (a == "--compare") cl.compare = value("a node id, or NODE.PORT");
    else if (a == "--lighting") {
      cl.lighting = value("a lighting preset or an environment file");
      const bool preset = cl.lighting == "graph" || cl.lighting == "studio" || cl.lighting == "overcast" || cl.lighting == "flash";
      if (!preset && !std::filesystem::is_regular_file(cl.lighting))
        throw std::invalid_argument("--lighting: '" + cl.lighting + "' is neither graph, studio, overcast, flash nor an environment file");
    }
    else if (a == "--background") {
      cl.background = value("dark, grey or environment");
      if (cl.background != "dark" && cl.background != "grey" && cl.background != "environment")
        throw std::invalid_argument("--background: '" + cl.background + "' is not dark, grey or environment");
    }
    else if (a == "--timeout") {
      const std::string v = value("a number of seconds");
      try {
        cl.timeoutSeconds = std::stod(v);
      } catch (const std::exception&) {
        throw std::invalid_argument("--timeout: '" + v + "' is not a number of seconds");
      }
      if (!(cl.timeoutSeconds > 0)) throw std::invalid_argument("--timeout must be positive");
    } else if (!a.empty() && a[0] == '-') {
      throw std::invalid_argument("unknown option '" + a + "'");
    } else if (cl.graph.empty()) {
      cl.graph = a;
    } else {
      throw std::invalid_argument("only one graph file can be opened (got '" + cl.graph.string() + "' and '" + a + "')");
    }
  }
  return cl;
}

bool waitUntilCooked(MainWindow& window, double timeoutSeconds) {
  QElapsedTimer t;
  t.start();
  int quietChecks = 0;
  while (t.elapsed() < timeoutSeconds * 1000) {
    QApplication::processEvents(QEventLoop::AllEvents, 50);
    // Idle with the head shown, or idle with a failure that keeps it from showing.
    // The preview's head and lighting are made on the background pool: wait for them too.
    const bool done = !window.scheduler().busy() && !threadPoolBusy() && window.preview().lightingReady() &&
                      (!window.preview().expectsHead() || window.preview().hasHead() || !nodesInError(window).empty());
    quietChecks = done ? quietChecks + 1 : 0;
    if (quietChecks >= 5) {
      window.preview().update();
      QApplication::processEvents(QEventLoop::AllEvents, 50);
      return true;
    }
    QThread::msleep(10);
  }
  return false;
}

std::vector<std::pair<std::string, std::string>> nodesInError(MainWindow& window) {
  std::vector<std::pair<std::string, std::string>> failed;
  for (const auto& [id, node] : window.model().graph().nodes())
    if (const NodeStatus s = window.scheduler().status(id); s.state == NodeState::Error) failed.push_back({id, s.message});
  return failed;
}

bool saveWindowScreenshot(MainWindow& window, const std::filesystem::path& file) {
  const QPixmap shot = window.grab();
  if (shot.isNull() || !shot.save(QString::fromStdString(file.string()))) {
    std::cerr << "skingraph: cannot write the screenshot " << file << "\n";
    return false;
  }
  return true;
}

}  // namespace skg
