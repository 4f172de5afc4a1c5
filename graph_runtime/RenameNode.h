#pragma once
// Renaming a node. A node's id is what links, a preset's exposed
// parameters, named outputs and inputs, and `skingraph-cook --set ID.PARAM`
// and `--only ID` use, so a rename carries every one of them along: the
// links into and out of the node (with their keys: a key names an entry of a
// multi-input, such as a region, and keeps its meaning), and metadata's
// "exposed" targets ("id.param"), "outputs" ("from": "id.port") and "inputs"
// ("to": "id.port"). Parameters, type and editor state (position) stay; the
// node's content hash does not include its id, so cached results stay valid.

#include <string>

#include "Graph.h"

namespace skg {

// Throws GraphError (nothing changed) when `from` does not exist, or `to` is
// not a valid id or is taken. Renaming to the same id does nothing.
void renameNode(Graph& graph, const std::string& from, const std::string& to);

}  // namespace skg
