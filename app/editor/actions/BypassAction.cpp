#include "BypassAction.h"

#include <algorithm>

#include "EditorModel.h"
#include "GraphScene.h"

namespace skg {

QString toggleBypassOfSelection(EditorModel& model, GraphScene& scene) {
  const std::set<std::string> selected = scene.selectedNodes();
  if (selected.empty()) return "Bypass: select the nodes to bypass";
  const bool allBypassed =
      std::all_of(selected.begin(), selected.end(), [&](const std::string& id) { return model.graph().node(id).bypassed; });
  if (const std::string why = model.setBypassed(selected, !allBypassed); !why.empty())
    return "Bypass refused: " + QString::fromStdString(why);
  const QString what = selected.size() == 1 ? QString::fromStdString(*selected.begin()) : QString("%1 nodes").arg(selected.size());
  return QString(allBypassed ? "Restored %1" : "Bypassed %1: its inputs pass through").arg(what);
}

}  // namespace skg
