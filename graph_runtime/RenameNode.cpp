#include "RenameNode.h"

#include "Errors.h"

namespace skg {

namespace {

// "id.rest" -> "to.rest" when the text names `from`; anything else unchanged.
void renameEndpoint(nlohmann::json& value, const std::string& from, const std::string& to) {
  if (!value.is_string()) return;
  const std::string s = value.get<std::string>();
  if (s.size() > from.size() && s.compare(0, from.size(), from) == 0 && s[from.size()] == '.') value = to + s.substr(from.size());
}

void renameInMetadata(nlohmann::json& metadata, const std::string& from, const std::string& to) {
  if (!metadata.is_object()) return;
  if (auto it = metadata.find("exposed"); it != metadata.end() && it->is_array())
    for (auto& entry : *it)
      if (entry.is_object())
        if (auto t = entry.find("targets"); t != entry.end() && t->is_array())
          for (auto& target : *t) renameEndpoint(target, from, to);
  for (const auto& [list, field] : {std::pair{"outputs", "from"}, std::pair{"inputs", "to"}})
    if (auto it = metadata.find(list); it != metadata.end() && it->is_array())
      for (auto& entry : *it)
        if (entry.is_object())
          if (auto f = entry.find(field); f != entry.end()) renameEndpoint(*f, from, to);
}

}  // namespace

void renameNode(Graph& graph, const std::string& from, const std::string& to) {
  const GraphNode& old = graph.node(from);  // throws for an unknown id
  if (from == to) return;
  if (!isValidNodeId(to)) throw GraphError("'" + to + "' is not a valid node id: use letters, digits, '_' and '-'");
  if (graph.hasNode(to)) throw GraphError("a node '" + to + "' already exists");

  // Everything that names it, taken before the node goes (removing it removes its links).
  const GraphNode like = old;
  const ParamSet params = old.params;
  const nlohmann::json ui = old.ui;
  const bool bypassed = old.bypassed;
  std::vector<Link> links = old.inputs;
  for (const auto& [id, n] : graph.nodes())
    for (const Link& l : n.inputs)
      if (l.fromNode == from) links.push_back(l);

  graph.removeNode(from);
  graph.addNodeLike(like, to);
  for (const auto& [name, value] : params.values()) graph.setParam(to, name, value);
  graph.setUi(to, ui);
  graph.setBypassed(to, bypassed);
  for (Link l : links) {
    if (l.fromNode == from) l.fromNode = to;
    if (l.toNode == from) l.toNode = to;
    graph.connect(l.fromNode, l.fromPort, l.toNode, l.toPort, l.key);
  }
  nlohmann::json metadata = graph.metadata;
  renameInMetadata(metadata, from, to);
  graph.metadata = std::move(metadata);
}

}  // namespace skg
