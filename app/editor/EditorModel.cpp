#include "EditorModel.h"

#include "graph_runtime/Bypass.h"

#include <limits>

#include "EditCommands.h"
#include "graph_runtime/RenameNode.h"
#include "graph_runtime/Errors.h"
#include "graph_runtime/GraphFragment.h"
#include "graph_runtime/GraphInstance.h"

namespace skg {

struct EditorModel::Relay final : GraphObserver {
  explicit Relay(EditorModel& m) : model(m) {}
  void nodeAdded(const std::string& id) override { Q_EMIT model.nodeAdded(id); }
  void nodeRemoved(const std::string& id) override { Q_EMIT model.nodeRemoved(id); }
  void linkAdded(const Link& l) override { Q_EMIT model.linkAdded(l); }
  void linkRemoved(const Link& l) override { Q_EMIT model.linkRemoved(l); }
  void paramChanged(const std::string& n, const std::string& p) override { Q_EMIT model.paramChanged(n, p); }
  void uiChanged(const std::string& n) override { Q_EMIT model.uiChanged(n); }
  void bypassChanged(const std::string& n) override { Q_EMIT model.bypassChanged(n); }
  void dirtied(const std::set<std::string>& ids) override {
    ++model.generation_;
    Q_EMIT model.dirtied(ids);
  }
  EditorModel& model;
};

EditorModel::EditorModel(const NodeRegistry& registry, QObject* parent)
    : QObject(parent), relay_(std::make_unique<Relay>(*this)), graph_(registry) {
  graph_.addObserver(relay_.get());
}

EditorModel::~EditorModel() {
  undo_.clear();  // commands refer to the graph: drop them first
  graph_.removeObserver(relay_.get());
}

void EditorModel::reset(const Graph& graph, const std::filesystem::path& path) {
  undo_.clear();
  graph_ = graph;  // assignment keeps this graph's observers
  path_ = path;
  ++generation_;
  ++mergeSerial_;
  Q_EMIT graphReset();
  Q_EMIT pathChanged();
}

void EditorModel::setPath(const std::filesystem::path& path) {
  path_ = path;
  if (!path.empty()) graph_.baseDir = path.parent_path();
  Q_EMIT pathChanged();
}

QPointF EditorModel::nodePosition(const GraphNode& node) {
  auto get = [&](const char* k) { return node.ui.contains(k) && node.ui[k].is_number() ? node.ui[k].get<double>() : 0.0; };
  return {get("x"), get("y")};
}

std::string EditorModel::addNode(const std::string& type, QPointF pos, std::string* newId) {
  try {
    Graph fragment(graph_.registry());
    const std::string id = fragment.addNode(type);
    fragment.setUi(id, {{"x", pos.x()}, {"y", pos.y()}});
    const auto ids = addFragment(fragment, pos, QString("Add %1").arg(QString::fromStdString(type)));
    if (newId) *newId = ids.front();
    return {};
  } catch (const std::exception& e) {
    return e.what();
  }
}

void EditorModel::removeNodes(const std::set<std::string>& ids) {
  std::set<std::string> present;
  for (const auto& id : ids)
    if (graph_.hasNode(id)) present.insert(id);
  if (present.empty()) return;
  undo_.push(new RemoveNodesCommand(*this, present));
}

std::string EditorModel::connectPorts(const std::string& fromNode, const std::string& fromPort,
                                      const std::string& toNode, const std::string& toPort) {
  if (std::string why = graph_.checkConnect(fromNode, fromPort, toNode, toPort); !why.empty()) return why;
  const InputPortSpec* in = graph_.node(toNode).type->findInput(toPort);
  Link link{fromNode, fromPort, toNode, toPort, in->multi ? fromNode : std::string{}};
  std::vector<Link> replaced;
  for (const Link& l : graph_.node(toNode).inputs)
    if (l.toPort == toPort && (!in->multi || l.key == link.key)) {
      if (l == link) return {};  // already connected: nothing to do
      replaced.push_back(l);
    }
  undo_.push(new ConnectCommand(*this, link, replaced));
  return {};
}

void EditorModel::disconnectLink(const Link& link) { undo_.push(new DisconnectCommand(*this, link)); }

std::string EditorModel::setParam(const std::string& node, const std::string& param, const ParamValue& value,
                                  int mergeKey) {
  return setParams(node, {{param, value}}, mergeKey);
}

std::string EditorModel::setParams(const std::string& node, const std::vector<std::pair<std::string, ParamValue>>& values,
                                   int mergeKey) {
  std::vector<ParamEdit> edits;
  for (const auto& [param, value] : values) edits.push_back({node, param, value});
  return pushParamEdits(edits, mergeKey);
}

std::string EditorModel::setParamOnNodes(const std::vector<std::string>& nodes, const std::string& param, const ParamValue& value,
                                         int mergeKey) {
  std::vector<ParamEdit> edits;
  for (const std::string& node : nodes) edits.push_back({node, param, value});
  return pushParamEdits(edits, mergeKey);
}

std::string EditorModel::setParamTargets(const std::vector<std::pair<std::string, std::string>>& targets, const ParamValue& value,
                                         int mergeKey) {
  std::vector<ParamEdit> edits;
  for (const auto& [node, param] : targets) edits.push_back({node, param, value});
  return pushParamEdits(edits, mergeKey);
}

// Every edit validated first (all or nothing); one step when any value changes. Unchanged
// entries stay in the step, so a gesture's successive steps keep one shape and merge.
std::string EditorModel::pushParamEdits(const std::vector<ParamEdit>& edits, int mergeKey) {
  std::vector<SetParamCommand::Change> changes;
  for (const ParamEdit& e : edits) {
    try {
      const GraphNode& n = graph_.node(e.node);
      const ParamSpec* spec = n.type->findParam(e.param);
      if (!spec) throw GraphError("no parameter '" + e.param + "'");
      validateParam(*spec, e.value);
      changes.push_back({e.node, e.param, *n.params.find(e.param), e.value});
    } catch (const std::exception& ex) {
      return "node '" + e.node + "', parameter '" + e.param + "': " + ex.what();
    }
  }
  if (std::all_of(changes.begin(), changes.end(), [](const auto& c) { return c.before == c.after; })) return {};
  undo_.push(new SetParamCommand(*this, std::move(changes), mergeKey ? mergeSerial_ * 64 + mergeKey : 0));
  return {};
}

std::string EditorModel::resetParam(const std::string& node, const std::string& param) {
  const ParamSpec* spec = graph_.node(node).type->findParam(param);
  if (!spec) return node + ": no parameter '" + param + "'";
  return setParam(node, param, spec->defaultValue);
}

std::string EditorModel::setBypassed(const std::set<std::string>& ids, bool on) {
  std::set<std::string> change;
  for (const std::string& id : ids) {
    const GraphNode& n = graph_.node(id);
    if (n.bypassed == on) continue;
    if (const std::string why = on ? whyCannotBypass(*n.type) : std::string(); !why.empty()) return "node '" + id + "': " + why;
    change.insert(id);
  }
  if (change.empty()) return {};
  undo_.push(new SetBypassCommand(*this, change, on));
  return {};
}

std::string EditorModel::setInstance(const std::string& id, std::shared_ptr<const GraphInstance> instance, const QString& label,
                                     std::vector<std::string>* lost) {
  try {
    Graph probe = graph_;  // a dry run on a silent copy
    std::vector<std::string> dropped = replaceInstance(probe, id, instance);
    if (lost) *lost = std::move(dropped);
  } catch (const std::exception& e) {
    return e.what();
  }
  undo_.push(new SetInstanceCommand(*this, id, std::move(instance), label));
  return {};
}

std::string EditorModel::renameNode(const std::string& from, const std::string& to) {
  if (from == to) return {};
  try {
    Graph probe = graph_;  // a copy: no observers, so the dry run is silent
    skg::renameNode(probe, from, to);
  } catch (const std::exception& e) {
    return e.what();
  }
  undo_.push(new RenameNodeCommand(*this, from, to));
  return {};
}

void EditorModel::moveNodes(const std::map<std::string, QPointF>& from, const std::map<std::string, QPointF>& to) {
  if (from == to || to.empty()) return;
  undo_.push(new MoveNodesCommand(*this, from, to));
}

std::vector<std::string> EditorModel::addFragment(const Graph& fragment, QPointF at, const QString& label) {
  if (fragment.nodes().empty()) return {};
  double minX = std::numeric_limits<double>::max(), minY = minX;
  for (const auto& [id, n] : fragment.nodes()) {
    const QPointF p = nodePosition(n);
    minX = std::min(minX, p.x());
    minY = std::min(minY, p.y());
  }
  // Rename against the document first, then push a command that keeps those ids.
  Graph probe = graph_;  // a copy: no observers, so the dry run is silent
  const auto ids = skg::addFragment(probe, fragment, false, at.x() - minX, at.y() - minY);
  std::set<std::string> added;
  for (const auto& [from, to] : ids) added.insert(to);
  undo_.push(new AddFragmentCommand(*this, extractFragment(probe, added), label));
  return {added.begin(), added.end()};
}

void EditorModel::setMetadata(const nlohmann::json& metadata, const QString& label) {
  if (metadata == graph_.metadata) return;
  undo_.push(new SetMetadataCommand(*this, graph_.metadata, metadata, label));
}

}  // namespace skg
