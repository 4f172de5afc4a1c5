#include "Graph.h"

#include "Bypass.h"
#include "GraphInstance.h"

#include <algorithm>
#include <cctype>
#include <functional>

#include "Errors.h"

namespace skg {
namespace {

std::string typeList(const std::vector<ValueType>& types) {
  std::string s;
  for (ValueType t : types) s += (s.empty() ? "" : " or ") + std::string(valueTypeName(t));
  return s;
}

std::string defaultIdStem(const std::string& type) {
  std::string stem;
  for (std::size_t i = 0; i < type.size(); ++i) {
    const char c = type[i];
    if (std::isupper(static_cast<unsigned char>(c)) && i > 0 && !std::isupper(static_cast<unsigned char>(type[i - 1])))
      stem += '_';
    stem += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return stem.empty() ? "node" : stem;
}

}  // namespace

bool isValidNodeId(const std::string& id) {
  if (id.empty() || id.size() > 128) return false;
  return std::all_of(id.begin(), id.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'; });
}

std::pair<std::string, std::string> splitEndpoint(const std::string& endpoint) {
  const auto dot = endpoint.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == endpoint.size() || endpoint.find('.', dot + 1) != std::string::npos)
    throw GraphError("'" + endpoint + "' is not a port: expected NODE.PORT");
  return {endpoint.substr(0, dot), endpoint.substr(dot + 1)};
}

Graph& Graph::operator=(const Graph& other) {
  if (this != &other) {
    metadata = other.metadata;
    baseDir = other.baseDir;
    registry_ = other.registry_;
    nodes_ = other.nodes_;
  }
  return *this;
}

void Graph::removeObserver(GraphObserver* o) { observers_.erase(std::remove(observers_.begin(), observers_.end(), o), observers_.end()); }

const GraphNode& Graph::node(const std::string& id) const {
  auto it = nodes_.find(id);
  if (it == nodes_.end()) throw GraphError("no node '" + id + "' in the graph");
  return it->second;
}

GraphNode& Graph::mutableNode(const std::string& id) { return const_cast<GraphNode&>(node(id)); }

std::string Graph::addNode(const std::string& type, std::string id) {
  GraphNode n;
  n.type = &registry_->get(type);
  return addTypedNode(std::move(n), defaultIdStem(type), std::move(id));
}

std::string Graph::addInstance(std::shared_ptr<const GraphInstance> instance, std::string id) {
  if (!instance) throw GraphError("a graph instance needs contents");
  GraphNode n;
  n.ownType = std::shared_ptr<const NodeTypeInfo>(instance, &instance->type);
  n.type = n.ownType.get();
  const std::string stem = isValidNodeId(instance->preset) ? instance->preset : "instance";
  n.instance = std::move(instance);
  return addTypedNode(std::move(n), stem, std::move(id));
}

std::string Graph::addNodeLike(const GraphNode& like, std::string id) {
  return like.instance ? addInstance(like.instance, std::move(id)) : addNode(like.type->name, std::move(id));
}

std::string Graph::addTypedNode(GraphNode n, const std::string& stem, std::string id) {
  if (id.empty()) {
    for (int i = 1;; ++i) {
      id = stem + std::to_string(i);
      if (!nodes_.count(id)) break;
    }
  }
  if (!isValidNodeId(id)) throw GraphError("'" + id + "' is not a valid node id: use letters, digits, '_' and '-'");
  if (nodes_.count(id)) throw GraphError("a node '" + id + "' already exists");
  n.id = id;
  for (const ParamSpec& p : n.type->params) n.params.set(p.name, p.defaultValue);
  nodes_.emplace(id, std::move(n));
  notify([&](GraphObserver& o) { o.nodeAdded(id); });
  notifyDirty(id);
  return id;
}

void Graph::removeNode(const std::string& id) {
  node(id);
  const std::set<std::string> affected = downstream(id);
  std::vector<Link> removed = nodes_.at(id).inputs;
  for (auto& [otherId, other] : nodes_) {
    auto& ins = other.inputs;
    for (auto it = ins.begin(); it != ins.end();) {
      if (it->fromNode == id) {
        removed.push_back(*it);
        it = ins.erase(it);
      } else {
        ++it;
      }
    }
  }
  nodes_.erase(id);
  for (const Link& l : removed) notify([&](GraphObserver& o) { o.linkRemoved(l); });
  notify([&](GraphObserver& o) { o.nodeRemoved(id); });
  std::set<std::string> still;
  for (const auto& a : affected)
    if (nodes_.count(a)) still.insert(a);
  if (!still.empty()) notify([&](GraphObserver& o) { o.dirtied(still); });
}

void Graph::renameNode(const std::string& id, const std::string& newId) {
  if (id == newId) return;
  GraphNode n = node(id);
  if (!isValidNodeId(newId)) throw GraphError("'" + newId + "' is not a valid node id: use letters, digits, '_' and '-'");
  if (nodes_.count(newId)) throw GraphError("a node '" + newId + "' already exists");
  // Links and observers see a removal and an addition: ids are identities.
  std::vector<Link> outgoing;
  for (const auto& [otherId, other] : nodes_)
    for (const Link& l : other.inputs)
      if (l.fromNode == id) outgoing.push_back(l);
  removeNode(id);
  n.id = newId;
  for (Link& l : n.inputs) l.toNode = newId;
  std::vector<Link> incoming = n.inputs;
  n.inputs.clear();
  nodes_.emplace(newId, std::move(n));
  notify([&](GraphObserver& o) { o.nodeAdded(newId); });
  for (const Link& l : incoming) connect(l.fromNode, l.fromPort, newId, l.toPort, l.key);
  for (const Link& l : outgoing) connect(newId, l.fromPort, l.toNode, l.toPort, l.key == id ? newId : l.key);
  notifyDirty(newId);
}

std::string Graph::checkConnect(const std::string& fromNode, const std::string& fromPort, const std::string& toNode,
                                const std::string& toPort, const std::string& key) const {
  auto fi = nodes_.find(fromNode);
  if (fi == nodes_.end()) return "no node '" + fromNode + "' in the graph";
  auto ti = nodes_.find(toNode);
  if (ti == nodes_.end()) return "no node '" + toNode + "' in the graph";
  const OutputPortSpec* out = fi->second.type->findOutput(fromPort);
  if (!out) return "node '" + fromNode + "' (" + fi->second.type->name + ") has no output '" + fromPort + "'";
  const InputPortSpec* in = ti->second.type->findInput(toPort);
  if (!in) return "node '" + toNode + "' (" + ti->second.type->name + ") has no input '" + toPort + "'";
  if (std::find(in->accepts.begin(), in->accepts.end(), out->type) == in->accepts.end())
    return "cannot connect '" + fromNode + "." + fromPort + "' (" + std::string(valueTypeName(out->type)) + ") to '" + toNode + "." +
           toPort + "' (" + typeList(in->accepts) + "): the types differ";
  if (fromNode == toNode || (!bulkLinks_ && downstream(toNode).count(fromNode)))
    return "cannot connect '" + fromNode + "." + fromPort + "' to '" + toNode + "." + toPort + "': the link would make a cycle";
  if (in->multi) {
    const std::string k = key.empty() ? fromNode : key;
    for (const Link& l : ti->second.inputs)
      if (l.toPort == toPort && l.key == k && !(l.fromNode == fromNode && l.fromPort == fromPort))
        return "input '" + toNode + "." + toPort + "' already has an entry '" + k + "' (from '" + l.fromNode + "." + l.fromPort + "')";
  } else if (!key.empty()) {
    return "input '" + toNode + "." + toPort + "' takes one link; a key ('" + key + "') is only for multi-inputs";
  }
  return {};
}

void Graph::connect(const std::string& fromNode, const std::string& fromPort, const std::string& toNode, const std::string& toPort,
                    std::string key) {
  if (std::string why = checkConnect(fromNode, fromPort, toNode, toPort, key); !why.empty()) throw GraphError(why);
  GraphNode& target = mutableNode(toNode);
  const bool multi = target.type->findInput(toPort)->multi;
  if (multi && key.empty()) key = fromNode;
  Link link{fromNode, fromPort, toNode, toPort, key};
  std::vector<Link> replaced;
  auto& ins = target.inputs;
  for (auto it = ins.begin(); it != ins.end();) {
    if (it->toPort == toPort && (!multi || it->key == key)) {
      replaced.push_back(*it);
      it = ins.erase(it);
    } else {
      ++it;
    }
  }
  ins.push_back(link);
  for (const Link& l : replaced) notify([&](GraphObserver& o) { o.linkRemoved(l); });
  notify([&](GraphObserver& o) { o.linkAdded(link); });
  notifyDirty(toNode);
}

void Graph::connect(const std::string& from, const std::string& to, std::string key) {
  auto [fn, fp] = splitEndpoint(from);
  auto [tn, tp] = splitEndpoint(to);
  connect(fn, fp, tn, tp, std::move(key));
}

void Graph::disconnect(const std::string& toNode, const std::string& toPort, const std::string& key) {
  GraphNode& target = mutableNode(toNode);
  if (!target.type->findInput(toPort))
    throw GraphError("node '" + toNode + "' (" + target.type->name + ") has no input '" + toPort + "'");
  std::vector<Link> removed;
  auto& ins = target.inputs;
  for (auto it = ins.begin(); it != ins.end();) {
    if (it->toPort == toPort && (key.empty() || it->key == key)) {
      removed.push_back(*it);
      it = ins.erase(it);
    } else {
      ++it;
    }
  }
  if (removed.empty()) return;
  for (const Link& l : removed) notify([&](GraphObserver& o) { o.linkRemoved(l); });
  notifyDirty(toNode);
}

const ParamSpec& Graph::paramSpec(const GraphNode& n, const std::string& param) const {
  const ParamSpec* spec = n.type->findParam(param);
  if (!spec) {
    std::string known;
    for (const auto& p : n.type->params) known += (known.empty() ? "" : ", ") + p.name;
    throw ParamError("node '" + n.id + "' (" + n.type->name + ") has no parameter '" + param + "'" +
                     (known.empty() ? std::string(" (it has none)") : " (it has: " + known + ")"));
  }
  return *spec;
}

void Graph::setParam(const std::string& nodeId, const std::string& param, const ParamValue& value) {
  GraphNode& n = mutableNode(nodeId);
  const ParamSpec& spec = paramSpec(n, param);
  try {
    validateParam(spec, value);
  } catch (const ParamError& e) {
    throw ParamError("node '" + nodeId + "' parameter '" + param + "': " + e.what());
  }
  if (const ParamValue* old = n.params.find(param); old && *old == value) return;
  n.params.set(param, value);
  notify([&](GraphObserver& o) { o.paramChanged(nodeId, param); });
  notifyDirty(nodeId);
}

void Graph::setParamJson(const std::string& nodeId, const std::string& param, const nlohmann::json& value) {
  const GraphNode& n = node(nodeId);
  const ParamSpec& spec = paramSpec(n, param);
  ParamValue v;
  try {
    v = paramFromJson(spec, value);
  } catch (const ParamError& e) {
    throw ParamError("node '" + nodeId + "' parameter '" + param + "': " + e.what());
  }
  setParam(nodeId, param, v);
}

void Graph::setParamText(const std::string& nodeId, const std::string& param, const std::string& text) {
  const GraphNode& n = node(nodeId);
  const ParamSpec& spec = paramSpec(n, param);
  ParamValue v;
  try {
    v = paramFromText(spec, text);
  } catch (const ParamError& e) {
    throw ParamError("node '" + nodeId + "' parameter '" + param + "': " + e.what());
  }
  setParam(nodeId, param, v);
}

void Graph::resetParam(const std::string& nodeId, const std::string& param) {
  const GraphNode& n = node(nodeId);
  setParam(nodeId, param, paramSpec(n, param).defaultValue);
}

void Graph::setBypassed(const std::string& nodeId, bool on) {
  GraphNode& n = mutableNode(nodeId);
  if (n.bypassed == on) return;
  if (on) {
    if (const std::string why = whyCannotBypass(*n.type); !why.empty()) throw GraphError("node '" + nodeId + "': " + why);
  }
  n.bypassed = on;
  notify([&](GraphObserver& o) { o.bypassChanged(nodeId); });
  notifyDirty(nodeId);
}

void Graph::setUi(const std::string& nodeId, nlohmann::json ui) {
  mutableNode(nodeId).ui = std::move(ui);
  notify([&](GraphObserver& o) { o.uiChanged(nodeId); });
}

std::vector<Link> Graph::links() const {
  std::vector<Link> all;
  for (const auto& [_, n] : nodes_) all.insert(all.end(), n.inputs.begin(), n.inputs.end());
  return all;
}

std::set<std::string> Graph::downstream(const std::string& id) const {
  std::map<std::string, std::vector<std::string>> consumers;
  for (const auto& [nid, n] : nodes_)
    for (const Link& l : n.inputs) consumers[l.fromNode].push_back(nid);
  std::set<std::string> seen{id};
  std::vector<std::string> stack{id};
  while (!stack.empty()) {
    const std::string cur = stack.back();
    stack.pop_back();
    auto it = consumers.find(cur);
    if (it == consumers.end()) continue;
    for (const auto& c : it->second)
      if (seen.insert(c).second) stack.push_back(c);
  }
  return seen;
}

void Graph::endBulkLinks() {
  bulkLinks_ = false;
  // Kahn's algorithm: repeatedly take the nodes whose inputs are all taken;
  // whatever is left lies on a cycle or downstream of one.
  std::map<std::string, std::size_t> pending;
  std::map<std::string, std::vector<const std::string*>> consumers;
  for (const auto& [id, n] : nodes_) {
    pending[id] += n.inputs.size();
    for (const Link& l : n.inputs) consumers[l.fromNode].push_back(&id);
  }
  std::vector<const std::string*> ready;
  for (const auto& [id, count] : pending)
    if (count == 0) ready.push_back(&id);
  std::size_t taken = 0;
  while (!ready.empty()) {
    const std::string* id = ready.back();
    ready.pop_back();
    ++taken;
    for (const std::string* c : consumers[*id])
      if (--pending[*c] == 0) ready.push_back(c);
  }
  if (taken == nodes_.size()) return;
  for (const auto& [id, count] : pending)
    if (count > 0) throw GraphError("the links make a cycle through node '" + id + "' (or feed one)");
}

std::vector<std::string> Graph::sinks() const {
  std::vector<std::string> out;
  for (const auto& [id, n] : nodes_)
    if (n.type->sink) out.push_back(id);
  return out;
}

std::vector<std::string> Graph::validate() const {
  std::set<std::string> all;
  for (const auto& [id, _] : nodes_) all.insert(id);
  return validate(all);
}

std::vector<std::string> Graph::validate(const std::set<std::string>& only) const {
  std::vector<std::string> problems;
  for (const auto& [id, n] : nodes_) {
    if (!only.count(id)) continue;
    // A bypassed node needs only the inputs it passes through; a bypassed sink, none.
    const std::vector<std::string> through = n.bypassed ? bypassInputs(*n.type) : std::vector<std::string>{};
    for (const InputPortSpec& in : n.type->inputs) {
      if (n.bypassed ? std::find(through.begin(), through.end(), in.name) == through.end() : !in.required) continue;
      const bool linked = std::any_of(n.inputs.begin(), n.inputs.end(), [&](const Link& l) { return l.toPort == in.name; });
      if (!linked) problems.push_back("node '" + id + "' (" + n.type->name + "): required input '" + in.name + "' is not connected");
    }
  }
  return problems;
}

void Graph::notifyDirty(const std::string& id) {
  if (observers_.empty()) return;
  const std::set<std::string> affected = downstream(id);
  notify([&](GraphObserver& o) { o.dirtied(affected); });
}

std::set<std::string> Graph::upstream(const std::vector<std::string>& ids) const {
  std::set<std::string> seen;
  std::vector<std::string> stack(ids.begin(), ids.end());
  while (!stack.empty()) {
    std::string id = std::move(stack.back());
    stack.pop_back();
    if (!hasNode(id) || !seen.insert(id).second) continue;
    for (const Link& l : node(id).inputs) stack.push_back(l.fromNode);
  }
  return seen;
}

}  // namespace skg
