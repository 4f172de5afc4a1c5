#include "GraphFragment.h"

#include "Errors.h"

namespace skg {

namespace {
// Values equal to the fresh node's are not set again: a default that is not
// yet valid (a required file path left empty) must still copy.
void copyParams(Graph& to, const std::string& id, const GraphNode& from) {
  for (const auto& [name, value] : from.params.values())
    if (const ParamValue* current = to.node(id).params.find(name); !current || !(*current == value)) to.setParam(id, name, value);
}
}  // namespace

Graph extractFragment(const Graph& graph, const std::set<std::string>& ids) {
  Graph fragment(graph.registry());
  for (const std::string& id : ids) {
    const GraphNode& n = graph.node(id);
    fragment.addNodeLike(n, id);
    copyParams(fragment, id, n);
    fragment.setUi(id, n.ui);
    fragment.setBypassed(id, n.bypassed);
  }
  for (const std::string& id : ids)
    for (const Link& l : graph.node(id).inputs)
      if (ids.count(l.fromNode)) fragment.connect(l.fromNode, l.fromPort, l.toNode, l.toPort, l.key);
  return fragment;
}

std::vector<Link> boundaryLinks(const Graph& graph, const std::set<std::string>& ids) {
  std::vector<Link> out;
  for (const Link& l : graph.links())
    if (ids.count(l.fromNode) != ids.count(l.toNode)) out.push_back(l);
  return out;
}

namespace {

std::string freshId(const Graph& graph, const std::map<std::string, std::string>& taken, const std::string& wanted) {
  auto used = [&](const std::string& id) {
    if (graph.hasNode(id)) return true;
    for (const auto& [from, to] : taken)
      if (to == id) return true;
    return false;
  };
  if (!used(wanted)) return wanted;
  // "grow_3" -> stem "grow": copies count up from the original's stem.
  std::string stem = wanted;
  if (auto us = stem.find_last_of('_'); us != std::string::npos && us + 1 < stem.size() &&
                                         stem.find_first_not_of("0123456789", us + 1) == std::string::npos)
    stem = stem.substr(0, us);
  for (int i = 2;; ++i)
    if (std::string id = stem + "_" + std::to_string(i); !used(id)) return id;
}

}  // namespace

std::map<std::string, std::string> addFragment(Graph& graph, const Graph& fragment, bool keepIds, double dx, double dy) {
  std::map<std::string, std::string> ids;
  for (const auto& [id, n] : fragment.nodes()) {
    if (keepIds && graph.hasNode(id)) throw GraphError("a node '" + id + "' already exists");
    ids[id] = keepIds ? id : freshId(graph, ids, id);
  }
  std::vector<std::string> added;
  try {
    for (const auto& [id, n] : fragment.nodes()) {
      graph.addNodeLike(n, ids.at(id));
      added.push_back(ids.at(id));
      copyParams(graph, ids.at(id), n);
      nlohmann::json ui = n.ui;
      if (ui.contains("x") && ui["x"].is_number()) ui["x"] = ui["x"].get<double>() + dx;
      if (ui.contains("y") && ui["y"].is_number()) ui["y"] = ui["y"].get<double>() + dy;
      graph.setUi(ids.at(id), std::move(ui));
      graph.setBypassed(ids.at(id), n.bypassed);
    }
    for (const Link& l : fragment.links())
      graph.connect(ids.at(l.fromNode), l.fromPort, ids.at(l.toNode), l.toPort, l.key);
  } catch (...) {
    for (auto it = added.rbegin(); it != added.rend(); ++it) graph.removeNode(*it);
    throw;
  }
  return ids;
}

}  // namespace skg
