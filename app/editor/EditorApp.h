#pragma once
// Start-up shared by the editor's main() and its GUI tests: the GL surface
// format (3.3 core, set before QApplication exists), the allocator tuning,
// and `--screenshot`.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace skg {

class MainWindow;

// Call before constructing QApplication.
void prepareEditorProcess();

struct EditorCommandLine {
  std::filesystem::path graph;       // empty: the default full-face graph
  std::filesystem::path screenshot;  // --screenshot FILE.png: cook, save the window, exit
  double timeoutSeconds = 600;       // --timeout for --screenshot
  std::string select;                // --select NODE: selected at start (inspector and 2D viewer show it)
  std::string lighting;                // --lighting: a LightingPreset name or an environment file
  std::string background;              // --background: dark, grey or environment
  std::string compare;                 // --compare NODE[.PORT]: B of the 2D viewer's A/B wipe
  bool help = false;
  bool version = false;
};
// Throws std::invalid_argument with a message naming the bad argument.
EditorCommandLine parseEditorCommandLine(const std::vector<std::string>& args);
std::string editorUsage();

// Waits (running the event loop) until the scheduler is idle and the preview
// shows the head with every input cooked, or the timeout passes. True when it cooked.
bool waitUntilCooked(MainWindow& window, double timeoutSeconds);
// Saves a picture of the whole window; false with a message on stderr on failure.
bool saveWindowScreenshot(MainWindow& window, const std::filesystem::path& file);
// Nodes whose last cook failed, with the reason (what --screenshot reports).
std::vector<std::pair<std::string, std::string>> nodesInError(MainWindow& window);

}  // namespace skg
