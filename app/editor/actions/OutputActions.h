#pragma once
// The editor's output actions: File -> Cook Outputs (Ctrl+E) writes every
// sink of the graph into a folder, with per-node progress and a summary of
// the files written; a node's menu offers "Export output '<port>'…" for each
// image, normal map, label map or mesh output (ExportOutput.h).

#include <filesystem>
#include <memory>
#include <string>
#include <utility>

#include <QObject>
#include <QPointer>

#include "ExportOutput.h"
#include "OutputCook.h"

class QMenu;
class QProgressDialog;
class QWidget;

namespace skg {

class EditorModel;

class OutputActions : public QObject {
  Q_OBJECT
public:
  // batch: no dialogs (the summary goes to message()). Owned by the window
  // as a member declared after the model and scheduler, so a running cook is
  // cancelled and joined before the cache it uses goes away.
  OutputActions(QWidget& window, EditorModel& model, MemoryCache& cache, bool batch);
  ~OutputActions() override;

  void addToFileMenu(QMenu* file);
  void addToNodeMenu(QMenu* menu, const std::string& node);

  // What the menu items do once their dialog has answered; the reason when
  // nothing started. Progress and the summary follow (OutputCook's signals).
  std::string cookOutputsInto(const std::filesystem::path& folder);
  std::string exportOutput(const std::string& node, const std::string& port, const ExportChoice& choice);
  OutputCook& cook() { return *cook_; }
  std::pair<int, int> lastProgress() const { return lastProgress_; }  // (done, total) of the last progress report

Q_SIGNALS:
  void message(const QString& text);

private:
  std::filesystem::path defaultFolder() const;
  void showProgress(const QString& title);
  void onFinished();

  QWidget& window_;
  EditorModel& model_;
  bool batch_;
  std::unique_ptr<OutputCook> cook_;
  QPointer<QProgressDialog> progress_;
  std::filesystem::path lastFolder_;
  std::pair<int, int> lastProgress_{0, 0};
};

}  // namespace skg
