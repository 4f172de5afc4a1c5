#include "OutputActions.h"

#include <algorithm>

#include <QFileDialog>
#include <QMenu>
#include <QMessageBox>
#include <QProgressDialog>

#include "../EditorModel.h"
#include "graph_runtime/Errors.h"

namespace skg {

OutputActions::OutputActions(QWidget& window, EditorModel& model, MemoryCache& cache, bool batch)
    : window_(window), model_(model), batch_(batch), cook_(std::make_unique<OutputCook>(cache)) {
  connect(cook_.get(), &OutputCook::progress, this, [this](int done, int total, const QString& node) {
    lastProgress_ = {done, total};
    if (!progress_) return;
    progress_->setMaximum(total);
    progress_->setValue(std::min(done, total));
    progress_->setLabelText(QString("%1 of %2 nodes: %3 done").arg(done).arg(total).arg(node));
  });
  connect(cook_.get(), &OutputCook::finished, this, &OutputActions::onFinished);
}

OutputActions::~OutputActions() = default;

std::filesystem::path OutputActions::defaultFolder() const {
  if (!lastFolder_.empty()) return lastFolder_;
  if (!model_.path().empty()) return model_.path().parent_path();
  return std::filesystem::current_path();
}

void OutputActions::addToFileMenu(QMenu* file) {
  file->addAction("&Cook Outputs…", QKeySequence(Qt::CTRL | Qt::Key_E), this, [this] {
    const QString dir = QFileDialog::getExistingDirectory(&window_, "Cook every output into", QString::fromStdString(defaultFolder().string()));
    if (dir.isEmpty()) return;
    if (const std::string why = cookOutputsInto(dir.toStdString()); !why.empty())
      QMessageBox::warning(&window_, "Cook Outputs", QString::fromStdString(why));
  });
}

void OutputActions::addToNodeMenu(QMenu* menu, const std::string& node) {
  const auto it = model_.graph().nodes().find(node);
  if (it == model_.graph().nodes().end()) return;
  for (const OutputPortSpec& out : it->second.type->outputs) {
    QAction* a = menu->addAction(QString::fromStdString("Export output '" + out.name + "'…"));
    if (exporterFor(out.type).empty()) {
      a->setEnabled(false);
      a->setToolTip("only images, normal maps, label maps and meshes are exported");
      continue;
    }
    connect(a, &QAction::triggered, this, [this, node, port = out.name, type = out.type] {
      ExportOutputDialog dialog(node, port, type, defaultFolder(), &window_);
      if (dialog.exec() != QDialog::Accepted) return;
      if (const std::string why = exportOutput(node, port, dialog.choice()); !why.empty())
        QMessageBox::warning(&window_, "Export", QString::fromStdString(why));
    });
  }
}

std::string OutputActions::cookOutputsInto(const std::filesystem::path& folder) {
  auto snapshot = std::make_unique<Graph>(model_.graph());
  std::vector<std::string> sinks = snapshot->sinks();
  OutputPolicy outputs;
  outputs.root = folder;
  if (std::string why = cook_->start(std::move(snapshot), std::move(sinks), outputs); !why.empty()) return why;
  lastFolder_ = folder;
  showProgress("Cook Outputs");
  return {};
}

std::string OutputActions::exportOutput(const std::string& node, const std::string& port, const ExportChoice& choice) {
  if (choice.path.empty() || !choice.path.is_absolute()) return "choose the file to write (an absolute path)";
  std::string sink;
  std::unique_ptr<Graph> g;
  try {
    g = graphWithExport(model_.graph(), node, port, choice, sink);
  } catch (const std::exception& e) {
    return e.what();
  }
  OutputPolicy outputs;
  outputs.root = choice.path.parent_path();
  outputs.allowOutside = true;  // the artist picked the file
  if (std::string why = cook_->start(std::move(g), {sink}, outputs); !why.empty()) return why;
  lastFolder_ = choice.path.parent_path();
  showProgress(QString::fromStdString("Export " + node + "." + port));
  return {};
}

void OutputActions::showProgress(const QString& title) {
  if (batch_) return;
  progress_ = new QProgressDialog("Cooking…", "Cancel", 0, 0, &window_);
  progress_->setWindowTitle(title);
  progress_->setAttribute(Qt::WA_DeleteOnClose);
  progress_->setMinimumDuration(300);
  connect(progress_, &QProgressDialog::canceled, cook_.get(), &OutputCook::cancel);
}

void OutputActions::onFinished() {
  if (progress_) {
    progress_->disconnect();
    progress_->close();
  }
  const OutputCookSummary& s = cook_->lastSummary();
  Q_EMIT message(s.text());
  if (batch_) return;
  auto* box = new QMessageBox(s.failures.empty() ? QMessageBox::Information : QMessageBox::Warning, "Outputs", s.text(),
                              QMessageBox::Ok, &window_);
  box->setAttribute(Qt::WA_DeleteOnClose);
  box->open();
}

}  // namespace skg
