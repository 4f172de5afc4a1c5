#pragma once
// Edit > Rename (F2 in the graph view): a new id for the selected node,
// through EditorModel::renameNode, so it is one undo step and links, a
// preset's exposed targets and named outputs follow; the ids are what
// `skingraph-cook --set ID.PARAM` and `--only ID` take.

#include <functional>

#include <QString>

class QWidget;

namespace skg {

class EditorModel;
class GraphScene;

// Asks `chooser` (given the current id; empty answer: cancelled) for the
// new id, or a dialog over `parent` when there is no chooser. Returns the
// message for the status bar: what was renamed, why not, or that one node
// must be selected. The renamed node is selected.
QString renameSelectedNode(QWidget* parent, EditorModel& model, GraphScene& scene,
                           const std::function<QString(const QString&)>& chooser);

}  // namespace skg
