#include "RenameNodeAction.h"

#include <QInputDialog>

#include "EditorModel.h"
#include "GraphScene.h"

namespace skg {

QString renameSelectedNode(QWidget* parent, EditorModel& model, GraphScene& scene,
                           const std::function<QString(const QString&)>& chooser) {
  const std::set<std::string> selected = scene.selectedNodes();
  if (selected.size() != 1) return "Rename: select one node";
  const QString from = QString::fromStdString(*selected.begin());
  QString to;
  if (chooser) {
    to = chooser(from);
  } else {
    bool ok = false;
    to = QInputDialog::getText(parent, "Rename node", "New id (letters, digits, _ and -):", QLineEdit::Normal, from, &ok);
    if (!ok) to.clear();
  }
  to = to.trimmed();
  if (to.isEmpty() || to == from) return {};
  if (const std::string why = model.renameNode(from.toStdString(), to.toStdString()); !why.empty())
    return "Rename refused: " + QString::fromStdString(why);
  scene.selectNodes({to.toStdString()});
  return QString("Renamed %1 to %2").arg(from, to);
}

}  // namespace skg
