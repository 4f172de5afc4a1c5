#include "LayoutActions.h"

#include "AutoLayout.h"
#include "EditorModel.h"
#include "GraphScene.h"
#include "NodeItem.h"

namespace skg {

bool autoLayoutGraph(EditorModel& model, const GraphScene& scene) {
  const Graph& g = model.graph();
  std::vector<LayoutBox> boxes;
  std::map<std::string, QPointF> from;
  for (const auto& [id, node] : g.nodes()) {
    const NodeItem* item = scene.nodeItem(id);
    boxes.push_back({id, item ? item->boundingRect().size() : QSizeF(170, 100)});
    from[id] = EditorModel::nodePosition(node);
  }
  std::vector<std::pair<std::string, std::string>> edges;
  for (const Link& l : g.links()) edges.push_back({l.fromNode, l.toNode});
  const auto to = layeredLayout(boxes, edges);
  if (to == from || to.empty()) return false;
  model.undoStack().beginMacro("Auto-layout");
  model.moveNodes(from, to);
  model.undoStack().endMacro();
  return true;
}

bool layOutIfUnplaced(EditorModel& model, const GraphScene& scene) {
  const Graph& g = model.graph();
  if (g.nodes().size() < 2) return false;
  for (const auto& [id, node] : g.nodes())
    if (node.ui.contains("x") || node.ui.contains("y")) return false;
  if (!autoLayoutGraph(model, scene)) return false;
  model.undoStack().clear();  // the layout is how the graph opened, not an edit
  return true;
}

}  // namespace skg
