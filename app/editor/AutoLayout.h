#pragma once
// A layered (Sugiyama-style) layout for node graphs: what the editor gives
// a graph that has no positions (one made by a script, docs/graphs/
// leeperrysmith.json) and what View > Auto-layout (L) applies on demand.
//
// 1. Layers by longest path from the sources, so every link runs left to
//    right (a DAG, as every SkinGraph graph is; nodes on a cycle, which the
//    runtime refuses, go to the first layer rather than looping).
// 2. Links that span several layers pass through invisible dummy nodes, so
//    the crossing reduction sees them.
// 3. Crossings reduced by barycentre sweeps, down and up, keeping the order
//    with the fewest crossings seen (Sugiyama, Tagawa and Toda 1981).
// 4. Coordinates: each layer a column as wide as its widest node; in a
//    column, nodes in order with a gap between them, each pulled towards the
//    mean height of its predecessors, never overlapping.
// Iterative throughout (no recursion on the graph's depth) and
// deterministic: the same graph always gets the same layout.

#include <map>
#include <string>
#include <utility>
#include <vector>

#include <QPointF>
#include <QSizeF>

namespace skg {

struct LayoutBox {
  std::string id;
  QSizeF size;
};

struct LayoutOptions {
  double columnGap = 90;  // between the widest node of a layer and the next layer
  double rowGap = 36;     // between nodes of one layer
};

// Top-left corner of every box. Edges name boxes by id (unknown ids and
// self-links are ignored).
std::map<std::string, QPointF> layeredLayout(const std::vector<LayoutBox>& boxes,
                                             const std::vector<std::pair<std::string, std::string>>& edges,
                                             const LayoutOptions& options = {});

// Crossings between links of adjacent layers for an order of each layer
// (exposed for tests): layers[i] lists node indices; edges join consecutive layers.
int countCrossings(const std::vector<std::vector<int>>& layers, const std::vector<std::pair<int, int>>& edges);

}  // namespace skg
