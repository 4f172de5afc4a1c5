#include "MainWindow.h"

#include <iostream>

#include <QApplication>
#include <QCheckBox>
#include <QClipboard>
#include <QCloseEvent>
#include <QComboBox>
#include <QDockWidget>
#include <QFileDialog>
#include <QStandardPaths>
#include <QHBoxLayout>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QSettings>
#include <QStatusBar>
#include <QVBoxLayout>

#include "CookScheduler.h"
#include "actions/OutputActions.h"
#include "actions/LayoutActions.h"
#include "actions/RenameNodeAction.h"
#include "actions/UndoFromAnyWidget.h"
#include "EditorModel.h"
#include "GraphScene.h"
#include "GraphView.h"
#include "ImageViewer.h"
#include "LinkItem.h"
#include "Inspector.h"
#include "NodeItem.h"
#include "NodePalette.h"
#include "GraphParamsPanel.h"
#include "PreviewPane.h"
#include "actions/BypassAction.h"
#include "actions/InstanceActions.h"
#include "graph_runtime/GraphInstance.h"
#include "graph_runtime/Bypass.h"
#include "PreviewWidget.h"
#include "ValueDisplay.h"
#include "graph_runtime/FileReferences.h"
#include "graph_runtime/GraphFile.h"
#include "graph_runtime/GraphFragment.h"
#include "graph_runtime/Preset.h"

namespace skg {

namespace fs = std::filesystem;
static const char* kMime = "application/x-skingraph-graph";

MainWindow::MainWindow(const NodeRegistry& registry, EditorOptions options, QWidget* parent)
    : QMainWindow(parent), registry_(registry), options_(std::move(options)),
      model_(std::make_unique<EditorModel>(registry)),
      scheduler_(std::make_unique<CookScheduler>(*model_, options_.cacheBytes)) {
  setObjectName("mainWindow");
  windowTag_ = std::to_string(QCoreApplication::applicationPid()) + "-" + std::to_string(reinterpret_cast<std::uintptr_t>(this));
  scene_ = new GraphScene(*model_, *scheduler_, this);
  palette_ = new NodePalette(registry_, this);
  view_ = new GraphView(scene_, palette_, this);
  setCentralWidget(view_);
  outputs_ = std::make_unique<OutputActions>(*this, *model_, scheduler_->cache(), options_.batch);
  connect(outputs_.get(), &OutputActions::message, this, [this](const QString& m) { showMessage(m, 20000); });
  buildDocks();
  buildMenus();
  statusBar()->showMessage("Ready");
  connect(scene_, &GraphScene::message, this, [this](const QString& m) { showMessage(m); });
  connect(inspector_, &Inspector::message, this, [this](const QString& m) { showMessage(m); });
  connect(scene_, &GraphScene::nodeSelectionChanged, this, &MainWindow::onSelectionChanged);
  connect(view_, &GraphView::addNodeRequested, this, [this](const QString& type, QPointF at) {
    std::string id;
    if (std::string why = model_->addNode(type.toStdString(), at, &id); !why.empty()) return showMessage(QString::fromStdString(why));
    scene_->selectNodes({id});
  });
  connect(view_, &GraphView::contextMenuRequested, this, [this](QPoint global, QPointF at) {
    QMenu menu(this);
    QGraphicsItem* hit = scene_->itemAt(at, view_->transform());
    while (hit && !dynamic_cast<NodeItem*>(hit)) hit = hit->parentItem();
    if (auto* node = dynamic_cast<NodeItem*>(hit)) {
      if (!node->isSelected()) scene_->selectNodes({node->id()});
      menu.addAction("Duplicate", this, &MainWindow::duplicateSelection);
      menu.addAction("Copy", this, &MainWindow::copySelection);
      menu.addAction("Delete", this, &MainWindow::deleteSelection);
      menu.addAction("Frame selection in a backdrop", this, [this] { scene_->frameSelection("Frame"); });
      QAction* bypass = menu.addAction(node->bypassed() ? "Restore (un-bypass)" : "Bypass", this,
                                       [this] { showMessage(toggleBypassOfSelection(*model_, *scene_)); });
      if (const std::string why = whyCannotBypass(node->nodeType()); !why.empty()) {
        bypass->setEnabled(false);
        bypass->setToolTip(QString::fromStdString(why));
      }
      if (node->isInstance()) {
        menu.addAction("Open Inside (double-click)", this, [this, id = node->id()] { openInstance(id); });
        const auto update = instances_->updateFor(node->id());
        QAction* u = menu.addAction(update ? QString("Update from Preset (revision %1)").arg(update->revision) : QString("Up to Date with Its Preset"),
                                    this, [this, id = node->id()] { showMessage(instances_->update(id), 20000); });
        u->setEnabled(update.has_value());
      }
      if (node->nodeType().name == "LafortuneView")
        menu.addAction("Show in the 3D preview", this, [this, id = node->id()] { preview_->setViewNode(id); });
      menu.addSeparator();
      outputs_->addToNodeMenu(&menu, node->id());
    } else {
      QMenu* add = menu.addMenu("Add node");
      std::map<std::string, QMenu*> byCategory;
      for (const std::string& t : registry_.typeNames()) {
        const std::string& c = registry_.get(t).category;
        if (!byCategory[c]) byCategory[c] = add->addMenu(QString::fromStdString(c));
        byCategory[c]->addAction(QString::fromStdString(t), this, [this, t, at] { Q_EMIT view_->addNodeRequested(QString::fromStdString(t), at); });
      }
      menu.addMenu(presetMenu_);
      menu.addAction("Paste", this, &MainWindow::paste);
      menu.addAction("Frame all", view_, &GraphView::frameAll);
    }
    menu.exec(global);
  });
  connect(&model_->undoStack(), &QUndoStack::cleanChanged, this, &MainWindow::updateTitle);
  connect(&model_->undoStack(), &QUndoStack::indexChanged, this, [this] { autosaveCurrent_ = false; });
  connect(model_.get(), &EditorModel::pathChanged, this, &MainWindow::updateTitle);
  connect(model_.get(), &EditorModel::nodeAdded, this, &MainWindow::updateThumbnailWants);
  connect(model_.get(), &EditorModel::nodeRemoved, this, &MainWindow::updateThumbnailWants);
  connect(model_.get(), &EditorModel::graphReset, this, &MainWindow::updateThumbnailWants);
  instances_ = std::make_unique<InstanceUpdates>(*model_, options_.presetDir);
  // After the scene has rebuilt its items for the edit (queued).
  for (auto signal : {&EditorModel::graphReset, &EditorModel::pathChanged})
    connect(model_.get(), signal, this, &MainWindow::refreshInstances, Qt::QueuedConnection);
  connect(model_.get(), &EditorModel::nodeAdded, this, &MainWindow::refreshInstances, Qt::QueuedConnection);
  connect(scene_, &GraphScene::nodeOpenRequested, this, [this](const std::string& id) { openInstance(id); });
  autosaveTimer_.setInterval(30000);
  connect(&autosaveTimer_, &QTimer::timeout, this, &MainWindow::autosaveNow);
  autosaveTimer_.start();
  resize(1600, 950);
  updateTitle();
  if (options_.offerRecovery)
    QTimer::singleShot(0, this, [this] {
      const auto found = findRecoveries();
      if (found.empty()) return;
      const Recovery& r = found.front();
      const auto answer = QMessageBox::question(
          this, "Recover", QString("SkinGraph found unsaved work from a session that did not close cleanly:\n%1\n\nRecover it?")
                               .arg(r.document.empty() ? QString("an untitled graph") : QString::fromStdString(r.document.string())));
      if (answer == QMessageBox::Yes) recover(r);
      else discardAutosave(r.autosaveFile);
    });
}

MainWindow::~MainWindow() {
  // An autosave this window leaves (it closed without saving, or the process
  // is going down) is no longer owned: the next editor may offer it.
  releaseAutosave(autosaveFile());
  // Views observe the model and scheduler: they go first.
  delete view_;
  delete scene_;
  delete preview_;
  delete viewer_;
  delete inspector_;
  delete graphParams_;
  scheduler_.reset();
}

void MainWindow::buildDocks() {
  inspector_ = new Inspector(*model_);
  viewer_ = new ImageViewer(*model_, *scheduler_);
  preview_ = new PreviewWidget(*model_, *scheduler_);
  auto dock = [this](const QString& title, QWidget* w, Qt::DockWidgetArea area) {
    auto* d = new QDockWidget(title, this);
    d->setObjectName(title);
    d->setWidget(w);
    addDockWidget(area, d);
    return d;
  };
  auto* previewPane = new PreviewPane(*model_, preview_);
  QDockWidget* p = dock("3D Preview", previewPane, Qt::RightDockWidgetArea);
  QDockWidget* i = dock("Inspector", inspector_, Qt::RightDockWidgetArea);
  // Half the right column each: about a dozen inspector rows at 1600x950, where the dock's
  // default split left four beside a preview taller than it is wide.
  resizeDocks({p, i}, {50, 50}, Qt::Vertical);
  graphParams_ = new GraphParamsPanel(*model_);
  connect(graphParams_, &GraphParamsPanel::message, this, [this](const QString& m) { showMessage(m); });
  tabifyDockWidget(i, dock("Graph Parameters", graphParams_, Qt::RightDockWidgetArea));
  i->raise();
  QDockWidget* v = dock("2D Viewer", viewer_, Qt::LeftDockWidgetArea);
  v->setMinimumWidth(360);
}

void MainWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu("&File");
  file->addAction("&New", QKeySequence::New, this, [this] {
    if (maybeSave()) newDocument();
  });
  file->addAction("&Open…", QKeySequence::Open, this, [this] {
    if (!maybeSave()) return;
    const QString f = QFileDialog::getOpenFileName(this, "Open graph", QString(), "SkinGraph graphs (*.json)");
    if (!f.isEmpty()) openFile(f.toStdString());
  });
  recentMenu_ = file->addMenu("Open &Recent");
  rebuildRecentMenu();
  file->addAction("&Save", QKeySequence::Save, this, &MainWindow::save);
  file->addAction("Save &As…", QKeySequence::SaveAs, this, [this] {
    const fs::path f = askSavePath();
    if (!f.empty()) saveTo(f);
  });
  file->addSeparator();
  outputs_->addToFileMenu(file);
  file->addSeparator();
  presetMenu_ = file->addMenu("Insert &Preset");
  presetNodesMenu_ = file->addMenu("Insert Preset as &Nodes");
  rebuildPresetMenu();
  file->addSeparator();
  file->addAction("&Quit", QKeySequence::Quit, this, &QWidget::close);

  QMenu* edit = menuBar()->addMenu("&Edit");
  QAction* undo = model_->undoStack().createUndoAction(this, "&Undo");
  undo->setShortcut(QKeySequence::Undo);
  QAction* redo = model_->undoStack().createRedoAction(this, "&Redo");
  redo->setShortcut(QKeySequence::Redo);
  edit->addAction(undo);
  edit->addAction(redo);
  new UndoFromAnyWidget(*this, model_->undoStack());  // and from a focused text field (owned by this window)
  edit->addSeparator();
  edit->addAction("&Copy", QKeySequence::Copy, this, &MainWindow::copySelection);
  edit->addAction("&Paste", QKeySequence::Paste, this, &MainWindow::paste);
  edit->addAction("D&uplicate", QKeySequence(Qt::CTRL | Qt::Key_D), this, &MainWindow::duplicateSelection);
  // F2 in the graph view (GraphView's keys), so F2 in a field stays the field's.
  auto rename = [this] {
    if (const QString m = renameSelectedNode(this, *model_, *scene_, renameChooser_); !m.isEmpty()) showMessage(m);
  };
  edit->addAction("&Rename…\tF2", this, rename);
  connect(view_, &GraphView::renameRequested, this, rename);
  auto bypass = [this] { showMessage(toggleBypassOfSelection(*model_, *scene_)); };
  edit->addAction("&Bypass\tB", this, bypass);
  connect(view_, &GraphView::bypassRequested, this, bypass);
  QAction* del = edit->addAction("&Delete", this, &MainWindow::deleteSelection);
  del->setShortcuts({QKeySequence::Delete, QKeySequence(Qt::Key_Backspace)});
  edit->addAction("Select &All", QKeySequence::SelectAll, this, [this] {
    for (QGraphicsItem* i : scene_->items())
      if (dynamic_cast<NodeItem*>(i)) i->setSelected(true);
  });
  edit->addAction("&Frame Selection in a Backdrop", QKeySequence(Qt::CTRL | Qt::Key_G), this, [this] { scene_->frameSelection("Frame"); });

  QMenu* viewMenu = menuBar()->addMenu("&View");
  viewMenu->addAction("Frame &All", view_, &GraphView::frameAll);
  // L in the graph view (GraphView's keys, like F and A), so L stays a letter in fields.
  auto layOut = [this] {
    if (autoLayoutGraph(*model_, *scene_)) view_->frameAll();
  };
  viewMenu->addAction("Auto-&layout\tL", this, layOut);
  connect(view_, &GraphView::autoLayoutRequested, this, layOut);
  viewMenu->addAction("Frame &Selected", view_, &GraphView::frameSelected);
  for (QDockWidget* d : findChildren<QDockWidget*>()) viewMenu->addAction(d->toggleViewAction());
}

void MainWindow::showMessage(const QString& text, int ms) {
  lastMessage_ = text;
  statusBar()->showMessage(text, ms);
}

void MainWindow::reportError(const QString& title, const QString& text) {
  showMessage(text);
  if (options_.batch) std::cerr << "skingraph: " << text.toStdString() << "\n";
  else QMessageBox::warning(this, title, text);
}

void MainWindow::updateTitle() {
  const fs::path& p = model_->path();
  setWindowTitle(QString("%1[*]%2 — SkinGraph")
                     .arg(p.empty() ? QString("untitled") : QString::fromStdString(p.filename().string()))
                     .arg(isReadOnly() ? " [read-only preset]" : ""));
  setWindowModified(model_->isModified());
}

void MainWindow::updateThumbnailWants() {
  std::vector<std::string> nodes;
  for (const auto& [id, n] : model_->graph().nodes())
    if (thumbnailOutput(*n.type) >= 0) nodes.push_back(id);
  scheduler_->setWanted("thumbnails", 2, nodes);
}

void MainWindow::onSelectionChanged() {
  const auto sel = scene_->selectedNodes();
  const std::string id = sel.size() == 1 ? *sel.begin() : std::string();
  inspector_->showNodes(sel);
  if (!id.empty()) viewer_->showNode(id);
  preview_->showSelection(id);
}

// --- Files ----------------------------------------------------------------------

void MainWindow::newDocument() {
  removeAutosave();
  model_->reset(Graph(registry_), {});
  autosaveCurrent_ = true;
}

bool MainWindow::openFile(const fs::path& path) {
  try {
    Graph g = loadGraph(path, registry_);
    removeAutosave();
    model_->reset(g, path);
    const bool laidOut = layOutIfUnplaced(*model_, *scene_);
    autosaveCurrent_ = true;
    addRecent(path);
    view_->frameAll();
    showMessage(QString("Opened %1 (%2 nodes%3)")
                    .arg(QString::fromStdString(path.string()))
                    .arg(g.nodes().size())
                    .arg(laidOut ? ", laid out: the file has no positions" : ""));
    return true;
  } catch (const std::exception& e) {
    reportError("Open", QString::fromStdString(e.what()));
    return false;
  }
}

bool MainWindow::isShippedPreset(const fs::path& path) const {
  if (options_.presetDir.empty() || path.empty()) return false;
  std::error_code ec;
  const fs::path dir = fs::weakly_canonical(options_.presetDir, ec);
  const fs::path file = fs::weakly_canonical(path, ec);
  if (ec || dir.empty()) return false;
  const fs::path inside = file.lexically_relative(dir);  // as OutputPaths checks its sandbox
  return !inside.empty() && inside != "." && *inside.begin() != "..";
}

bool MainWindow::isReadOnly() const { return isShippedPreset(model_->path()); }

fs::path MainWindow::askSavePath() {
  if (savePathChooser_) return savePathChooser_();
  const QString f = QFileDialog::getSaveFileName(this, isReadOnly() ? "Save a copy of the preset as" : "Save graph as",
                                                 QString::fromStdString(saveDialogStart().string()), "SkinGraph graphs (*.json)");
  return f.toStdString();
}

bool MainWindow::saveTo(const fs::path& path) {
  // Shipped presets are shared by every graph and every artist: an edit is
  // saved as a new file, never over them.
  if (isShippedPreset(path)) {
    reportError("Save", QString::fromStdString(path.string() +
                                               " is a shipped preset and read-only; save the graph under another name (File > Save As)"));
    return false;
  }
  try {
    const fs::path previousAutosave = autosaveFile();
    const int rebased = rebaseInputsFor(path);
    model_->setPath(path);
    saveDocument(model_->graph(), path);
    model_->markSaved();
    discardAutosave(previousAutosave);
    removeAutosave();
    addRecent(path);
    showMessage("Saved " + QString::fromStdString(path.string()) +
                (rebased ? QString(" (%1 input path(s) rewritten for its folder)").arg(rebased) : QString()));
    return true;
  } catch (const std::exception& e) {
    reportError("Save", QString::fromStdString(e.what()));
    return false;
  }
}

fs::path MainWindow::saveDialogStart() const {
  // The graph's own folder, except for a shipped preset (saving there is
  // refused) or a graph never saved: then the user's documents.
  const fs::path& current = model_->path();
  if (!current.empty() && !isReadOnly()) return current;
  const QString docs = QStandardPaths::writableLocation(QStandardPaths::DocumentsLocation);
  const fs::path base = docs.isEmpty() ? fs::current_path() : fs::path(docs.toStdString());
  return base / (current.empty() ? fs::path("untitled.json") : current.filename());
}

int MainWindow::rebaseInputsFor(const fs::path& path) {
  // Relative input paths name files from the graph's folder; saved into
  // another one they must be rewritten to name the same files (FileReferences.h).
  const fs::path from = model_->graph().baseDir, to = path.parent_path();
  std::error_code ec;
  if (to.empty() || fs::absolute(from, ec).lexically_normal() == fs::absolute(to, ec).lexically_normal()) return 0;
  Graph copy = model_->graph();
  const std::vector<PathChange> changes = rebaseInputPaths(copy, to);
  if (changes.empty()) return 0;
  model_->undoStack().beginMacro("Save As: input paths for the new folder");
  for (const PathChange& c : changes) {
    if (c.instance) model_->setInstance(c.node, c.instance, "Save As: paths inside instance " + QString::fromStdString(c.node));
    else model_->setParam(c.node, c.param, ParamValue(c.after));
  }
  model_->undoStack().endMacro();
  return int(changes.size());
}

bool MainWindow::save() {
  if (model_->path().empty() || isReadOnly()) {
    const fs::path f = askSavePath();
    return !f.empty() && saveTo(f);
  }
  return saveTo(model_->path());
}

fs::path MainWindow::autosaveFile() const { return autosavePathFor(model_->path(), windowTag_); }

void MainWindow::autosaveNow() {
  if (!model_->isModified() || autosaveCurrent_) return;
  try {
    writeAutosave(model_->graph(), model_->path(), autosaveFile());
    autosaveCurrent_ = true;
  } catch (const std::exception& e) {
    showMessage(QString("Autosave failed: %1").arg(e.what()));
  }
}

void MainWindow::removeAutosave() { discardAutosave(autosaveFile()); }

bool MainWindow::recover(const Recovery& r) {
  try {
    Graph g = loadRecovery(r, registry_);
    model_->reset(g, r.document);
    // The recovered graph is not what is on disk: it shows as modified until saved.
    model_->undoStack().resetClean();
    updateTitle();
    discardAutosave(r.autosaveFile);
    autosaveCurrent_ = false;
    view_->frameAll();
    showMessage("Recovered " + QString::fromStdString(r.autosaveFile.string()));
    return true;
  } catch (const std::exception& e) {
    showMessage(QString("Recovery failed: %1").arg(e.what()));
    return false;
  }
}

bool MainWindow::maybeSave() {
  if (!model_->isModified()) return true;
  const auto answer = QMessageBox::warning(this, "Unsaved changes",
                                           QString("%1 has unsaved changes. Save them?")
                                               .arg(model_->path().empty() ? QString("The graph")
                                                                            : QString::fromStdString(model_->path().filename().string())),
                                           QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
  if (answer == QMessageBox::Cancel) return false;
  if (answer == QMessageBox::Save) return save();
  return true;
}

void MainWindow::closeEvent(QCloseEvent* e) {
  if (!maybeSave()) return e->ignore();
  removeAutosave();  // a clean close: nothing to recover
  e->accept();
}

void MainWindow::addRecent(const fs::path& path) {
  QSettings settings("SkinGraph", "editor");
  QStringList recent = settings.value("recent").toStringList();
  const QString p = QString::fromStdString(fs::absolute(path).string());
  recent.removeAll(p);
  recent.prepend(p);
  while (recent.size() > 10) recent.removeLast();
  settings.setValue("recent", recent);
  rebuildRecentMenu();
}

void MainWindow::rebuildRecentMenu() {
  recentMenu_->clear();
  const QStringList recent = QSettings("SkinGraph", "editor").value("recent").toStringList();
  for (const QString& p : recent)
    recentMenu_->addAction(p, this, [this, p] {
      if (maybeSave()) openFile(p.toStdString());
    });
  recentMenu_->setEnabled(!recent.isEmpty());
}

void MainWindow::rebuildPresetMenu() {
  presetMenu_->clear();
  presetNodesMenu_->clear();
  for (const PresetEntry& e : findPresets(presetSearchPath(options_.presetDir))) {
    presetMenu_->addAction(QString::fromStdString(e.name), this, [this, path = e.path] { insertPreset(path); })
        ->setToolTip(QString::fromStdString(e.path.string()) + " as one node, its exposed parameters in the inspector");
    presetNodesMenu_->addAction(QString::fromStdString(e.name), this, [this, path = e.path] { insertPresetNodes(path); })
        ->setToolTip(QString::fromStdString(e.path.string()) + ": its nodes, framed");
  }
}

void MainWindow::refreshInstances() {
  instances_->refresh();
  std::size_t stale = 0;
  for (const auto& [id, n] : model_->graph().nodes())
    if (NodeItem* item = scene_->nodeItem(id); item && n.instance) {
      item->setUpdateAvailable(instances_->updateFor(id).has_value());
      stale += item->updateAvailable();
    }
  // Said when one more becomes stale, not at every refresh (each node added refreshes).
  if (stale > staleInstances_) showMessage(QString("%1 instance(s) have a changed preset: right-click one, Update from Preset").arg(stale));
  staleInstances_ = stale;
}

void MainWindow::changeEvent(QEvent* e) {
  QMainWindow::changeEvent(e);
  if (e->type() == QEvent::ActivationChange && isActiveWindow()) refreshInstances();
}

MainWindow* MainWindow::openInstance(const std::string& id) {
  if (!model_->graph().hasNode(id) || !model_->graph().node(id).instance) return nullptr;
  const GraphInstancePtr inst = model_->graph().node(id).instance;
  EditorOptions options = options_;
  options.offerRecovery = false;
  auto* w = new MainWindow(registry_, options);
  w->setAttribute(Qt::WA_DeleteOnClose);
  bool opened = false;
  if (const auto file = instances_->presetFile(*inst)) opened = w->openFile(*file);
  if (!opened) {  // no preset of that name here: what the instance holds, as a new graph
    Graph copy = inst->contents;
    copy.baseDir = model_->graph().baseDir;
    w->model_->reset(copy, {});
    w->view_->frameAll();
    w->showMessage(QString("The contents of instance %1 (preset '%2' is not on the preset path): save them to make a preset")
                       .arg(QString::fromStdString(id), QString::fromStdString(inst->preset)));
  }
  w->show();
  return w;
}

// --- Edit -----------------------------------------------------------------------

void MainWindow::copySelection() {
  const auto ids = scene_->selectedNodes();
  if (ids.empty()) return;
  const std::string text = graphToJson(extractFragment(model_->graph(), ids)).dump(1);
  auto* mime = new QMimeData;
  mime->setData(kMime, QByteArray::fromStdString(text));
  mime->setText(QString::fromStdString(text));
  QApplication::clipboard()->setMimeData(mime);
  showMessage(QString("Copied %1 node(s)").arg(ids.size()));
}

void MainWindow::paste() {
  const QMimeData* mime = QApplication::clipboard()->mimeData();
  if (!mime) return;
  const QByteArray data = mime->hasFormat(kMime) ? mime->data(kMime) : mime->text().toUtf8();
  try {
    const Graph fragment = graphFromJson(upgradeGraphDocument(nlohmann::json::parse(data.toStdString()), "clipboard"), registry_, "clipboard");
    const QPoint local = view_->mapFromGlobal(QCursor::pos());
    const QPointF at = view_->mapToScene(view_->rect().contains(local) ? local : view_->rect().center());
    const auto ids = model_->addFragment(fragment, at, "Paste");
    scene_->selectNodes({ids.begin(), ids.end()});
  } catch (const std::exception& e) {
    showMessage(QString("Paste: the clipboard holds no SkinGraph nodes (%1)").arg(e.what()));
  }
}

void MainWindow::duplicateSelection() {
  const auto ids = scene_->selectedNodes();
  if (ids.empty()) return;
  const Graph fragment = extractFragment(model_->graph(), ids);
  QPointF topLeft(1e300, 1e300);
  for (const auto& id : ids) {
    const QPointF p = EditorModel::nodePosition(model_->graph().node(id));
    topLeft = QPointF(std::min(topLeft.x(), p.x()), std::min(topLeft.y(), p.y()));
  }
  const auto added = model_->addFragment(fragment, topLeft + QPointF(40, 40), "Duplicate");
  scene_->selectNodes({added.begin(), added.end()});
}

void MainWindow::deleteSelection() {
  if (scene_->connecting()) return;
  const auto ids = scene_->selectedNodes();
  model_->undoStack().beginMacro("Delete");
  for (QGraphicsItem* i : scene_->selectedItems())
    if (auto* l = dynamic_cast<LinkItem*>(i); l && !ids.count(l->link().toNode) && !ids.count(l->link().fromNode))
      model_->disconnectLink(l->link());
  model_->removeNodes(ids);
  model_->undoStack().endMacro();
}

void MainWindow::insertPreset(const fs::path& path) {
  std::string id;
  if (const std::string why = placeInstance(*model_, path, view_->mapToScene(view_->rect().center()), &id); !why.empty())
    return showMessage(QString::fromStdString(why));
  scene_->selectNodes({id});
  showMessage(QString("Inserted preset %1 as instance %2: its exposed parameters are in the inspector, double-click to open it")
                  .arg(QString::fromStdString(path.stem().string()), QString::fromStdString(id)));
}

void MainWindow::insertPresetNodes(const fs::path& path) {
  try {
    const Graph preset = loadGraph(path, registry_);
    const PresetInfo info = presetInfo(preset, path.string());
    Graph prefixed(registry_);
    skg::insertPreset(prefixed, preset, info, path.stem().string());
    const QPointF at = view_->mapToScene(view_->rect().center());
    model_->undoStack().beginMacro("Insert preset " + QString::fromStdString(path.stem().string()));
    const auto ids = model_->addFragment(prefixed, at, "Insert preset");
    scene_->selectNodes({ids.begin(), ids.end()});
    scene_->frameSelection(QString::fromStdString(path.stem().string()));
    model_->undoStack().endMacro();
    showMessage(QString("Inserted preset %1 (%2 nodes)").arg(QString::fromStdString(path.stem().string())).arg(ids.size()));
  } catch (const std::exception& e) {
    showMessage(QString::fromStdString(e.what()));
  }
}

}  // namespace skg
