#include "EditCommands.h"

#include "graph_runtime/ExposeParam.h"

#include "EditorModel.h"
#include "graph_runtime/GraphInstance.h"
#include "graph_runtime/GraphFragment.h"
#include "graph_runtime/RenameNode.h"

namespace skg {

namespace {
void setPosition(Graph& g, const std::string& id, QPointF p) {
  nlohmann::json ui = g.node(id).ui;
  ui["x"] = p.x();
  ui["y"] = p.y();
  g.setUi(id, std::move(ui));
}
}  // namespace

AddFragmentCommand::AddFragmentCommand(EditorModel& model, Graph fragment, const QString& label)
    : model_(model), fragment_(std::move(fragment)) {
  setText(label);
}

void AddFragmentCommand::redo() { skg::addFragment(model_.mutableGraph(), fragment_, true); }

void AddFragmentCommand::undo() {
  for (const auto& [id, n] : fragment_.nodes()) model_.mutableGraph().removeNode(id);
}

RemoveNodesCommand::RemoveNodesCommand(EditorModel& model, const std::set<std::string>& ids)
    : model_(model),
      removed_(extractFragment(model.graph(), ids)),
      cut_(boundaryLinks(model.graph(), ids)),
      metadataBefore_(model.graph().metadata),
      metadataAfter_(metadataWithoutNodes(model.graph().metadata, ids)) {
  setText(ids.size() == 1 ? QString("Delete %1").arg(QString::fromStdString(*ids.begin()))
                          : QString("Delete %1 nodes").arg(ids.size()));
}

void RemoveNodesCommand::redo() {
  for (const auto& [id, n] : removed_.nodes()) model_.mutableGraph().removeNode(id);
  if (metadataAfter_ != metadataBefore_) {
    model_.mutableGraph().metadata = metadataAfter_;
    Q_EMIT model_.metadataChanged();
  }
}

void RemoveNodesCommand::undo() {
  Graph& g = model_.mutableGraph();
  skg::addFragment(g, removed_, true);
  for (const Link& l : cut_) g.connect(l.fromNode, l.fromPort, l.toNode, l.toPort, l.key);
  if (metadataAfter_ != metadataBefore_) {
    g.metadata = metadataBefore_;
    Q_EMIT model_.metadataChanged();
  }
}

ConnectCommand::ConnectCommand(EditorModel& model, Link link, std::vector<Link> replaced)
    : model_(model), link_(std::move(link)), replaced_(std::move(replaced)) {
  setText(QString("Connect %1.%2 to %3.%4")
              .arg(QString::fromStdString(link_.fromNode), QString::fromStdString(link_.fromPort),
                   QString::fromStdString(link_.toNode), QString::fromStdString(link_.toPort)));
}

void ConnectCommand::redo() {
  model_.mutableGraph().connect(link_.fromNode, link_.fromPort, link_.toNode, link_.toPort, link_.key);
}

void ConnectCommand::undo() {
  Graph& g = model_.mutableGraph();
  g.disconnect(link_.toNode, link_.toPort, link_.key);
  for (const Link& l : replaced_) g.connect(l.fromNode, l.fromPort, l.toNode, l.toPort, l.key);
}

DisconnectCommand::DisconnectCommand(EditorModel& model, Link link) : model_(model), link_(std::move(link)) {
  setText(QString("Disconnect %1.%2").arg(QString::fromStdString(link_.toNode), QString::fromStdString(link_.toPort)));
}

void DisconnectCommand::redo() { model_.mutableGraph().disconnect(link_.toNode, link_.toPort, link_.key); }

void DisconnectCommand::undo() {
  model_.mutableGraph().connect(link_.fromNode, link_.fromPort, link_.toNode, link_.toPort, link_.key);
}

SetParamCommand::SetParamCommand(EditorModel& model, std::vector<Change> changes, int mergeSerial)
    : model_(model), changes_(std::move(changes)), mergeSerial_(mergeSerial) {
  std::set<std::string> nodes, params;
  for (const Change& c : changes_) nodes.insert(c.node), params.insert(c.param);
  QStringList names;
  for (const std::string& p : params) names << QString::fromStdString(p);
  if (nodes.size() == 1) setText(QString("Set %1.%2").arg(QString::fromStdString(*nodes.begin()), names.join(", ")));
  else setText(QString("Set %1 on %2 nodes").arg(names.join(", ")).arg(nodes.size()));
}

void SetParamCommand::redo() {
  for (const Change& c : changes_) model_.mutableGraph().setParam(c.node, c.param, c.after);
}
void SetParamCommand::undo() {
  for (auto it = changes_.rbegin(); it != changes_.rend(); ++it) model_.mutableGraph().setParam(it->node, it->param, it->before);
}

bool SetParamCommand::mergeWith(const QUndoCommand* other) {
  const auto* o = dynamic_cast<const SetParamCommand*>(other);
  if (!o || o->mergeSerial_ != mergeSerial_ || o->changes_.size() != changes_.size()) return false;
  for (std::size_t i = 0; i < changes_.size(); ++i)
    if (o->changes_[i].node != changes_[i].node || o->changes_[i].param != changes_[i].param) return false;
  for (std::size_t i = 0; i < changes_.size(); ++i) changes_[i].after = o->changes_[i].after;
  return true;
}

MoveNodesCommand::MoveNodesCommand(EditorModel& model, std::map<std::string, QPointF> from,
                                   std::map<std::string, QPointF> to)
    : model_(model), from_(std::move(from)), to_(std::move(to)) {
  setText(to_.size() == 1 ? QString("Move %1").arg(QString::fromStdString(to_.begin()->first))
                          : QString("Move %1 nodes").arg(to_.size()));
}

void MoveNodesCommand::apply(const std::map<std::string, QPointF>& positions) {
  for (const auto& [id, p] : positions)
    if (model_.graph().hasNode(id)) setPosition(model_.mutableGraph(), id, p);
}
void MoveNodesCommand::redo() { apply(to_); }
void MoveNodesCommand::undo() { apply(from_); }

RenameNodeCommand::RenameNodeCommand(EditorModel& model, std::string from, std::string to)
    : model_(model), from_(std::move(from)), to_(std::move(to)) {
  setText(QString("Rename %1 to %2").arg(QString::fromStdString(from_), QString::fromStdString(to_)));
}

void RenameNodeCommand::apply(const std::string& from, const std::string& to) {
  const nlohmann::json before = model_.graph().metadata;
  renameNode(model_.mutableGraph(), from, to);  // checked by EditorModel::renameNode before the push
  if (model_.graph().metadata != before) Q_EMIT model_.metadataChanged();
}
void RenameNodeCommand::redo() { apply(from_, to_); }
void RenameNodeCommand::undo() { apply(to_, from_); }

SetBypassCommand::SetBypassCommand(EditorModel& model, std::set<std::string> ids, bool on)
    : model_(model), ids_(std::move(ids)), on_(on) {
  const QString what = ids_.size() == 1 ? QString::fromStdString(*ids_.begin()) : QString("%1 nodes").arg(ids_.size());
  setText(QString(on_ ? "Bypass %1" : "Restore %1").arg(what));
}

void SetBypassCommand::apply(bool on) {
  for (const std::string& id : ids_) model_.mutableGraph().setBypassed(id, on);  // checked by EditorModel::setBypassed
}
void SetBypassCommand::redo() { apply(on_); }
void SetBypassCommand::undo() { apply(!on_); }

SetInstanceCommand::SetInstanceCommand(EditorModel& model, std::string id, std::shared_ptr<const GraphInstance> after,
                                       const QString& label)
    : model_(model), id_(std::move(id)), after_(std::move(after)) {
  const GraphNode& n = model_.graph().node(id_);
  before_ = n.instance;
  params_ = n.params;
  links_ = n.inputs;
  for (const Link& l : model_.graph().links())
    if (l.fromNode == id_) links_.push_back(l);
  setText(label);
}

void SetInstanceCommand::redo() { replaceInstance(model_.mutableGraph(), id_, after_); }

void SetInstanceCommand::undo() {
  Graph& g = model_.mutableGraph();
  replaceInstance(g, id_, before_);
  for (const auto& [name, value] : params_.values()) g.setParam(id_, name, value);
  for (const Link& l : links_)
    if (g.checkConnect(l.fromNode, l.fromPort, l.toNode, l.toPort, l.key).empty()) g.connect(l.fromNode, l.fromPort, l.toNode, l.toPort, l.key);
}

SetMetadataCommand::SetMetadataCommand(EditorModel& model, nlohmann::json before, nlohmann::json after,
                                       const QString& label)
    : model_(model), before_(std::move(before)), after_(std::move(after)) {
  setText(label);
}

void SetMetadataCommand::redo() {
  model_.mutableGraph().metadata = after_;
  Q_EMIT model_.metadataChanged();
}
void SetMetadataCommand::undo() {
  model_.mutableGraph().metadata = before_;
  Q_EMIT model_.metadataChanged();
}

}  // namespace skg
