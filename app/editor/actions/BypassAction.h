#pragma once
// Edit > Bypass (B in the graph view, and the node's context menu): the
// selected nodes pass their inputs through instead of computing
// (graph_runtime/Bypass.h), or come back when all of them already were; one
// undo step either way. A type that cannot be bypassed is named and nothing changes.

#include <QString>

namespace skg {

class EditorModel;
class GraphScene;

// Returns the message for the status bar: what was bypassed or restored, or why not.
QString toggleBypassOfSelection(EditorModel& model, GraphScene& scene);

}  // namespace skg
