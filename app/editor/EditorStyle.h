#pragma once
// Colours shared by the graph view, the palette and the inspector: node
// headers by category, ports and links by value type.

#include <QColor>
#include <string>

#include "graph_runtime/NodeStatus.h"
#include "graph_runtime/Value.h"

namespace skg {

QColor categoryColor(const std::string& category);
QColor valueTypeColor(ValueType type);
QColor nodeStateColor(NodeState state);

}  // namespace skg
