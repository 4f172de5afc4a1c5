#pragma once
// The editor's window: the graph view in the middle, the inspector, the 2D
// viewer and the live 3D preview in docks, File/Edit/View menus. It wires the
// model (the document), the scheduler (all computation, off the UI thread)
// and the views together; it owns no computation itself.

#include <filesystem>
#include <functional>
#include <memory>

#include <QMainWindow>
#include <QTimer>

#include "Document.h"

class QCheckBox;
class QComboBox;
class QLabel;
class QMenu;

namespace skg {

class CookScheduler;
class EditorModel;
class GraphScene;
class GraphView;
class ImageViewer;
class Inspector;
class NodePalette;
class NodeRegistry;
class OutputActions;
class GraphParamsPanel;
class InstanceUpdates;
class PreviewWidget;

struct EditorOptions {
  std::filesystem::path presetDir;  // the install's presets folder (Insert Preset, the default graph)
  std::size_t cacheBytes = std::size_t(3) << 30;
  bool offerRecovery = true;        // ask about autosaves at start-up (tests drive recovery directly)
  bool batch = false;               // --screenshot: errors go to stderr, never to a modal dialog
};

class MainWindow : public QMainWindow {
  Q_OBJECT
public:
  MainWindow(const NodeRegistry& registry, EditorOptions options, QWidget* parent = nullptr);
  ~MainWindow() override;

  // File operations; each returns false (with the reason shown) when it did not happen.
  bool openFile(const std::filesystem::path& path);
  bool saveTo(const std::filesystem::path& path);  // refuses a shipped preset's file
  bool save();  // a new or read-only document asks for a file first
  // True while the document is a shipped preset (a file under the preset
  // folder): Save asks for a new file, and the title says so.
  bool isReadOnly() const;
  // Who answers "save as which file?" (default: a file dialog; tests answer
  // themselves). An empty path cancels.
  void setSavePathChooser(std::function<std::filesystem::path()> chooser) { savePathChooser_ = std::move(chooser); }
  // Tests answer the rename question (given the current id) instead of a dialog.
  void setRenameChooser(std::function<QString(const QString&)> chooser) { renameChooser_ = std::move(chooser); }
  // Where the Save As dialog opens: the graph's file (so its folder), or
  // for a shipped preset or a new graph, the user's documents folder.
  std::filesystem::path saveDialogStart() const;
  void newDocument();
  void autosaveNow();
  std::filesystem::path autosaveFile() const;
  bool recover(const Recovery& recovery);
  // Asks about unsaved changes: true when it is fine to discard the document.
  bool maybeSave();

  // Edit operations (also the menu actions).
  void copySelection();
  void paste();
  void duplicateSelection();
  void deleteSelection();
  // Places the preset as one node, a graph instance (actions/InstanceActions.h).
  void insertPreset(const std::filesystem::path& preset);
  // Pastes the preset's nodes, framed, to edit them in place.
  void insertPresetNodes(const std::filesystem::path& preset);
  // Opens what is inside an instance in a window of its own (null when `id` is
  // no instance): the preset's file when it is on the search path, else a copy.
  MainWindow* openInstance(const std::string& id);
  InstanceUpdates& instances() { return *instances_; }
  // Checks every instance against its preset and marks the stale ones (on
  // open, on every node added and whenever the window is activated).
  void refreshInstances();

  EditorModel& model() { return *model_; }
  CookScheduler& scheduler() { return *scheduler_; }
  GraphScene& scene() { return *scene_; }
  GraphView& view() { return *view_; }
  Inspector& inspector() { return *inspector_; }
  ImageViewer& viewer() { return *viewer_; }
  PreviewWidget& preview() { return *preview_; }
  GraphParamsPanel& graphParams() { return *graphParams_; }
  NodePalette& palette() { return *palette_; }
  OutputActions& outputs() { return *outputs_; }
  QString lastMessage() const { return lastMessage_; }

protected:
  void closeEvent(QCloseEvent* e) override;
  void changeEvent(QEvent* e) override;  // back in this window: presets may have changed

private:
  void buildMenus();
  void buildDocks();
  void showMessage(const QString& text, int ms = 8000);
  void reportError(const QString& title, const QString& text);
  void updateTitle();
  void updateThumbnailWants();
  void onSelectionChanged();
  void addRecent(const std::filesystem::path& path);
  void rebuildRecentMenu();
  void rebuildPresetMenu();
  void removeAutosave();

  const NodeRegistry& registry_;
  EditorOptions options_;
  std::unique_ptr<EditorModel> model_;
  std::unique_ptr<CookScheduler> scheduler_;
  std::unique_ptr<OutputActions> outputs_;  // after scheduler_: destroyed (its cook joined) first
  GraphScene* scene_ = nullptr;
  GraphView* view_ = nullptr;
  NodePalette* palette_ = nullptr;
  Inspector* inspector_ = nullptr;
  ImageViewer* viewer_ = nullptr;
  PreviewWidget* preview_ = nullptr;
  GraphParamsPanel* graphParams_ = nullptr;
  std::unique_ptr<InstanceUpdates> instances_;
  std::size_t staleInstances_ = 0;  // instances whose preset had changed at the last refresh
  QMenu* recentMenu_ = nullptr;
  QMenu* presetMenu_ = nullptr;
  QMenu* presetNodesMenu_ = nullptr;
  QTimer autosaveTimer_;
  std::function<std::filesystem::path()> savePathChooser_;
  std::function<QString(const QString&)> renameChooser_;
  std::filesystem::path askSavePath();
  // Rewrites relative input paths for a save into another folder (one undo step); how many changed.
  int rebaseInputsFor(const std::filesystem::path& path);
  bool isShippedPreset(const std::filesystem::path& path) const;
  QString lastMessage_;
  std::string windowTag_;
  bool autosaveCurrent_ = true;  // the autosave file (if any) holds the document as it is
};

}  // namespace skg
