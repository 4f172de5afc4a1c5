#pragma once
// Right-click a parameter in the inspector > Expose as a graph parameter…:
// proposes a name (the parameter's, made unique), its label, doc and range,
// lets the artist change them, and adds it to the graph's exposed list
// (graph_runtime/ExposeParam.h) as one undo step, with every selected node
// of the type as a target. Unexpose removes it (the node values stay).

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <QString>

#include "graph_runtime/Preset.h"

class QWidget;

namespace skg {

class EditorModel;

// Given the proposal, the parameter to expose (nullopt: cancelled). Tests pass one; empty: a dialog.
using ExposeChooser = std::function<std::optional<ExposedParam>(const ExposedParam& proposal)>;

// Returns the message for the status bar: what was exposed, why not, or "" when cancelled.
QString exposeParameter(QWidget* parent, EditorModel& model, const std::vector<std::pair<std::string, std::string>>& targets,
                        const ExposeChooser& chooser);
QString unexposeParameter(EditorModel& model, const std::string& name);

}  // namespace skg
