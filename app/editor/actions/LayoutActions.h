#pragma once
// Auto-layout in the editor (AutoLayout.h): View > Auto-layout (L in the
// graph view) lays the whole graph out as one undo step, and a graph opened
// with no positions at all (one made by a script) is laid out as it opens.

namespace skg {

class EditorModel;
class GraphScene;

// The graph laid out by layers from its nodes' drawn sizes and its links;
// one undo step ("Auto-layout"). False when there was nothing to move.
bool autoLayoutGraph(EditorModel& model, const GraphScene& scene);

// For a graph just opened: when it has two or more nodes and not one of
// them has a position, lays it out and keeps that as the opened state (no
// undo step, not marked modified). True when it did.
bool layOutIfUnplaced(EditorModel& model, const GraphScene& scene);

}  // namespace skg
