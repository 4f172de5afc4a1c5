#pragma once
// Fragments: a few nodes of a graph and the links among them, carried as a
// Graph of their own. The editor copies and pastes them (as graph-file JSON,
// so they travel between windows through the clipboard), duplicates them,
// and keeps one per delete so undo can restore the nodes exactly.

#include <map>
#include <set>
#include <string>
#include <vector>

#include "Graph.h"

namespace skg {

// The given nodes, with their parameters and UI state, and the links between
// them (links from or to other nodes are left out; see boundaryLinks()).
Graph extractFragment(const Graph& graph, const std::set<std::string>& ids);

// Links with exactly one end among `ids`: what deleting them cuts.
std::vector<Link> boundaryLinks(const Graph& graph, const std::set<std::string>& ids);

// Adds the fragment's nodes and links to `graph`. With keepIds the ids are
// kept (undo of a delete; a clash throws GraphError), otherwise each node gets
// a fresh id from its own ("grow" -> "grow_2"). UI positions move by (dx, dy).
// Returns fragment id -> id in `graph`. Either everything is added or, when
// something is refused, nothing is (the partial additions are rolled back).
std::map<std::string, std::string> addFragment(Graph& graph, const Graph& fragment, bool keepIds, double dx = 0,
                                               double dy = 0);

}  // namespace skg
