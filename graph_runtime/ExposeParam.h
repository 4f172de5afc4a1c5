#pragma once
// Exposing a graph's parameters (the editor's right-click > Expose): a named
// knob on the graph that sets one or more node parameters of one type, kept
// in metadata.exposed (Preset.h) so `skingraph-cook --set NAME=VALUE`, the
// editor's graph parameters panel and a host graph all see the same list.
// These return the new metadata and leave the graph alone: the editor
// applies it as one undoable step.

#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "Preset.h"

namespace skg {

// The metadata with `param` added. Refused with a GraphError saying why: a
// name that is not an identifier or is taken, a target that does not exist,
// targets of different types, a target already exposed under another name,
// or a range that is empty or outside every target's own.
nlohmann::json withExposed(const Graph& graph, const ExposedParam& param);
// The metadata without the exposed parameter `name` (GraphError if there is none).
nlohmann::json withoutExposed(const Graph& graph, const std::string& name);
// The metadata with every reference to the nodes `ids` dropped: their
// exposed targets (an exposed parameter left with none goes), and named
// outputs and inputs on them. Deleting nodes applies it, so a graph that
// exposes parameters still loads and cooks after an edit removed a target.
nlohmann::json metadataWithoutNodes(const nlohmann::json& metadata, const std::set<std::string>& ids);
// The name under which node.param is exposed, or "".
std::string exposedNameOf(const PresetInfo& info, const std::string& node, const std::string& param);

}  // namespace skg
