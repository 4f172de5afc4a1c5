#include "ExposeParam.h"

#include <algorithm>
#include <cmath>

#include "Errors.h"

namespace skg {
namespace {

bool isIdentifier(const std::string& s) {
  if (s.empty() || s.size() > 64 || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  return std::all_of(s.begin(), s.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

}  // namespace

std::string exposedNameOf(const PresetInfo& info, const std::string& node, const std::string& param) {
  for (const ExposedParam& e : info.exposed)
    for (const auto& [n, p] : e.targets)
      if (n == node && p == param) return e.name;
  return {};
}

nlohmann::json withExposed(const Graph& graph, const ExposedParam& param) {
  const PresetInfo info = presetInfo(graph, "this graph");
  const std::string what = "exposing '" + param.name + "': ";
  if (!isIdentifier(param.name))
    throw GraphError(what + "a name is letters, digits and '_' (not starting with a digit), as --set NAME=VALUE takes it");
  if (std::any_of(info.exposed.begin(), info.exposed.end(), [&](const ExposedParam& e) { return e.name == param.name; }))
    throw GraphError(what + "the graph already exposes a parameter of that name");
  if (param.targets.empty()) throw GraphError(what + "no parameter to expose");
  std::optional<ParamType> type;
  nlohmann::json targets = nlohmann::json::array();
  for (const auto& [node, p] : param.targets) {
    if (!graph.hasNode(node)) throw GraphError(what + "no node '" + node + "'");
    const ParamSpec* spec = graph.node(node).type->findParam(p);
    if (!spec) throw GraphError(what + "node '" + node + "' has no parameter '" + p + "'");
    if (type && *type != spec->type) throw GraphError(what + "its parameters have different types");
    type = spec->type;
    if (const std::string other = exposedNameOf(info, node, p); !other.empty())
      throw GraphError(what + node + "." + p + " is already exposed as '" + other + "'");
    if (param.min && spec->max && *param.min > *spec->max) throw GraphError(what + "the minimum is above " + node + "." + p + "'s maximum");
    if (param.max && spec->min && *param.max < *spec->min) throw GraphError(what + "the maximum is below " + node + "." + p + "'s minimum");
    targets.push_back(node + "." + p);
  }
  for (const auto& bound : {param.min, param.max})
    if (bound && !std::isfinite(*bound)) throw GraphError(what + "a range bound must be a finite number");
  if (param.min && param.max && *param.min > *param.max) throw GraphError(what + "the minimum is above the maximum");
  nlohmann::json entry = {{"name", param.name}, {"targets", targets}};
  if (!param.label.empty()) entry["label"] = param.label;
  if (!param.doc.empty()) entry["doc"] = param.doc;
  if (param.min) entry["min"] = *param.min;
  if (param.max) entry["max"] = *param.max;
  nlohmann::json md = graph.metadata.is_object() ? graph.metadata : nlohmann::json::object();
  if (!md.contains("exposed")) md["exposed"] = nlohmann::json::array();
  md["exposed"].push_back(std::move(entry));
  return md;
}

nlohmann::json metadataWithoutNodes(const nlohmann::json& metadata, const std::set<std::string>& ids) {
  if (!metadata.is_object()) return metadata;
  nlohmann::json md = metadata;
  // "NODE.PORT" or "NODE.PARAM": the node is everything before the last dot.
  auto onRemoved = [&](const nlohmann::json& endpoint) {
    if (!endpoint.is_string()) return false;
    const std::string s = endpoint.get<std::string>();
    const auto dot = s.rfind('.');
    return dot != std::string::npos && ids.count(s.substr(0, dot)) != 0;
  };
  if (md.contains("exposed") && md["exposed"].is_array()) {
    nlohmann::json kept = nlohmann::json::array();
    for (nlohmann::json e : md["exposed"]) {
      if (e.is_object() && e.contains("targets") && e["targets"].is_array()) {
        nlohmann::json targets = nlohmann::json::array();
        for (const auto& t : e["targets"])
          if (!onRemoved(t)) targets.push_back(t);
        if (targets.empty()) continue;
        e["targets"] = targets;
      }
      kept.push_back(std::move(e));
    }
    if (kept.empty()) md.erase("exposed");
    else md["exposed"] = kept;
  }
  for (const auto& [list, field] : {std::pair{"outputs", "from"}, std::pair{"inputs", "to"}}) {
    if (!md.contains(list) || !md[list].is_array()) continue;
    nlohmann::json kept = nlohmann::json::array();
    for (const auto& e : md[list])
      if (!(e.is_object() && e.contains(field) && onRemoved(e[field]))) kept.push_back(e);
    md[list] = kept;
  }
  return md;
}

nlohmann::json withoutExposed(const Graph& graph, const std::string& name) {
  presetInfo(graph, "this graph");  // a malformed list is reported, not edited
  nlohmann::json md = graph.metadata;
  auto& list = md["exposed"];
  const auto it = std::find_if(list.begin(), list.end(), [&](const nlohmann::json& e) { return e["name"] == name; });
  if (it == list.end()) throw GraphError("the graph exposes no parameter '" + name + "'");
  list.erase(it);
  if (list.empty()) md.erase("exposed");
  return md;
}

}  // namespace skg
