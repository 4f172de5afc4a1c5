#include "GraphScene.h"

#include <QGraphicsSceneMouseEvent>
#include <QPointer>
#include <QPen>

#include "CookScheduler.h"
#include "EditorModel.h"
#include "FrameItem.h"
#include "LinkItem.h"
#include "NodeItem.h"
#include "ThreadMailbox.h"
#include "ValueDisplay.h"
#include "graph_runtime/FileReferences.h"

namespace skg {

namespace {
nlohmann::json framesOf(const nlohmann::json& metadata) {
  if (metadata.contains("editor") && metadata["editor"].contains("frames") && metadata["editor"]["frames"].is_array())
    return metadata["editor"]["frames"];
  return nlohmann::json::array();
}
}  // namespace

GraphScene::GraphScene(EditorModel& model, CookScheduler& scheduler, QObject* parent)
    : QGraphicsScene(parent), model_(model), scheduler_(scheduler) {
  setBackgroundBrush(QColor(34, 34, 38));
  setItemIndexMethod(QGraphicsScene::BspTreeIndex);
  connect(&model_, &EditorModel::graphReset, this, &GraphScene::rebuild);
  connect(&model_, &EditorModel::nodeAdded, this, &GraphScene::addNodeItem);
  connect(&model_, &EditorModel::nodeRemoved, this, &GraphScene::removeNodeItem);
  connect(&model_, &EditorModel::linkAdded, this, &GraphScene::addLinkItem);
  connect(&model_, &EditorModel::linkRemoved, this, &GraphScene::removeLinkItem);
  connect(&model_, &EditorModel::uiChanged, this, &GraphScene::syncPosition);
  connect(&model_, &EditorModel::bypassChanged, this, [this](const std::string& id) {
    if (NodeItem* item = nodeItem(id)) item->setBypassed(model_.graph().node(id).bypassed);
  });
  connect(&model_, &EditorModel::metadataChanged, this, &GraphScene::rebuildFrames);
  // After the items are made (graphReset, nodeAdded above), so new ones are marked too.
  connect(&model_, &EditorModel::graphReset, this, &GraphScene::refreshFileProblems);
  connect(&model_, &EditorModel::nodeAdded, this, &GraphScene::refreshFileProblems);
  connect(&model_, &EditorModel::paramChanged, this, &GraphScene::refreshFileProblems);
  connect(&model_, &EditorModel::pathChanged, this, &GraphScene::refreshFileProblems);
  connect(&scheduler_, &CookScheduler::statusChanged, this, [this](const std::string& id) {
    if (NodeItem* n = nodeItem(id)) n->setStatus(scheduler_.status(id));
    else if (id.find('/') != std::string::npos) showInnerStatus(id);
  });
  connect(&scheduler_, &CookScheduler::resultReady, this, &GraphScene::updateThumbnail);
  connect(this, &QGraphicsScene::selectionChanged, this, &GraphScene::nodeSelectionChanged);
  rebuild();
  refreshFileProblems();
}

void GraphScene::showInnerStatus(const std::string& innerId) {
  const std::string outer = innerId.substr(0, innerId.find('/'));
  NodeItem* item = nodeItem(outer);
  if (!item) return;
  NodeStatus inner = scheduler_.status(innerId);
  const std::string where = innerId.substr(outer.size() + 1);
  if (inner.state == NodeState::Computing) {
    inner.message = "computing " + where + " inside";
    item->setStatus(inner);
  } else if (inner.state == NodeState::Error && inner.message.rfind("input '", 0) != 0) {
    inner.message = "inside, node '" + where + "' failed: " + inner.message;  // the cause, not the chain after it
    item->setStatus(inner);
  }
}

void GraphScene::refreshFileProblems() {
  std::map<std::string, std::pair<QString, QString>> problems;  // node -> whole text, short label
  for (const FileReference& ref : missingInputFiles(model_.graph())) {
    const std::size_t slash = ref.node.find('/');  // inside an instance: shown on the instance
    auto& [text, label] = problems[ref.node.substr(0, slash)];
    if (!text.isEmpty()) text += '\n';
    text += QString::fromStdString((slash == std::string::npos ? "" : "inside, " + ref.node.substr(slash + 1) + ": ") + describeMissing(ref));
    const QString one = QString::fromStdString(ref.param + " missing: " + ref.resolved.filename().string());
    label = label.isEmpty() ? one : label + ", " + QString::fromStdString(ref.param);
  }
  for (auto& [id, item] : nodes_) {
    auto it = problems.find(id);
    if (it == problems.end()) item->setFileProblem({});
    else item->setFileProblem(it->second.first, it->second.second);
  }
}

GraphScene::~GraphScene() {
  // ~QGraphicsScene removes the items, and removing a selected one emits
  // selectionChanged; forwarded as nodeSelectionChanged, that call would reach
  // this object when it is no longer a GraphScene (undefined behaviour that
  // UBSan reports as a bad downcast). Stop forwarding, then remove the items
  // while this is still a whole GraphScene.
  disconnect(this, &QGraphicsScene::selectionChanged, this, &GraphScene::nodeSelectionChanged);
  clear();
}

NodeItem* GraphScene::nodeItem(const std::string& id) const {
  auto it = nodes_.find(id);
  return it == nodes_.end() ? nullptr : it->second;
}

std::vector<LinkItem*> GraphScene::linkItems() const { return links_; }

std::set<std::string> GraphScene::selectedNodes() const {
  std::set<std::string> ids;
  for (QGraphicsItem* i : selectedItems())
    if (auto* n = dynamic_cast<NodeItem*>(i)) ids.insert(n->id());
  return ids;
}

void GraphScene::selectNodes(const std::set<std::string>& ids) {
  clearSelection();
  for (const auto& id : ids)
    if (NodeItem* n = nodeItem(id)) n->setSelected(true);
}

void GraphScene::rebuild() {
  dragFrom_ = nullptr;
  dragPath_ = nullptr;
  clear();
  nodes_.clear();
  links_.clear();
  frames_.clear();
  for (const auto& [id, n] : model_.graph().nodes()) addNodeItem(id);
  for (const Link& l : model_.graph().links()) addLinkItem(l);
  rebuildFrames();
}

void GraphScene::addNodeItem(const std::string& id) {
  const GraphNode& n = model_.graph().node(id);
  auto* item = new NodeItem(n);
  item->setPos(EditorModel::nodePosition(n));
  item->setStatus(scheduler_.status(id));
  addItem(item);
  nodes_[id] = item;
  connect(item, &NodeItem::openRequested, this, &GraphScene::nodeOpenRequested);
  connect(item, &NodeItem::moved, this, [this, item] {
    for (LinkItem* l : links_)
      if (l->from()->nodeItem() == item || l->to()->nodeItem() == item) l->updatePath();
  });
  updateThumbnail(id);
}

void GraphScene::removeNodeItem(const std::string& id) {
  auto it = nodes_.find(id);
  if (it == nodes_.end()) return;
  std::erase_if(links_, [&](LinkItem* l) {
    if (l->from()->nodeItem() != it->second && l->to()->nodeItem() != it->second) return false;
    delete l;
    return true;
  });
  if (dragFrom_ && dragFrom_->nodeItem() == it->second) {
    delete dragPath_;
    dragPath_ = nullptr;
    dragFrom_ = nullptr;
  }
  delete it->second;
  nodes_.erase(it);
}

void GraphScene::addLinkItem(const Link& link) {
  NodeItem* from = nodeItem(link.fromNode);
  NodeItem* to = nodeItem(link.toNode);
  if (!from || !to) return;
  PortItem* a = from->output(link.fromPort);
  PortItem* b = to->input(link.toPort);
  if (!a || !b) return;
  auto* item = new LinkItem(link, a, b);
  addItem(item);
  links_.push_back(item);
}

void GraphScene::removeLinkItem(const Link& link) {
  std::erase_if(links_, [&](LinkItem* l) {
    if (!(l->link() == link)) return false;
    delete l;
    return true;
  });
}

void GraphScene::syncPosition(const std::string& id) {
  NodeItem* item = nodeItem(id);
  if (!item || applyingModel_) return;
  const QPointF p = EditorModel::nodePosition(model_.graph().node(id));
  if (item->pos() != p) item->setPos(p);
}

void GraphScene::updateThumbnail(const std::string& id) {
  NodeItem* item = nodeItem(id);
  if (!item || item->thumbnailOutput() < 0) return;
  CachedResultPtr r = scheduler_.result(id);
  if (!r || std::size_t(item->thumbnailOutput()) >= r->outputs.size()) return;
  // Shrinking a 4096x2048 map takes tens of milliseconds: done on a pool
  // thread, so results arriving never stall the UI. The value is shared and
  // immutable; only the application mailbox and (on the UI thread) a guarded pointer are touched.
  ValuePtr value = r->outputs[std::size_t(item->thumbnailOutput())];
  const bool proxy = scheduler_.isProxy(id);
  QPointer<GraphScene> scene(this);
  ThreadMailbox* ui = applicationMailbox();
  auto& ticket = thumbnailTickets_[id];
  if (!ticket) ticket = std::make_shared<std::atomic<int>>(0);
  const int mine = ++*ticket;
  runOnThreadPool([ui, scene, id, r, value, proxy, ticket, mine, stats = thumbnailStats_] {
    if (ticket->load() != mine) {  // a newer result for this node is queued behind this one
      ++stats->skipped;
      return;
    }
    ++stats->drawn;
    DisplayOptions o;
    o.maxSide = 192;
    QImage picture = displayImage(*value, o);
    ui->post([scene, id, r, picture = std::move(picture), proxy] {
      if (!scene || scene->scheduler_.result(id) != r) return;  // gone, or a newer result is on its way
      if (NodeItem* n = scene->nodeItem(id)) n->setThumbnail(picture, proxy);
    });
  });
}

// --- Frames ----------------------------------------------------------------

void GraphScene::rebuildFrames() {
  for (FrameItem* f : frames_) delete f;
  frames_.clear();
  const nlohmann::json frames = framesOf(model_.graph().metadata);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const auto& j = frames[i];
    FrameData d{QString::fromStdString(j.value("title", std::string("Frame"))),
                QRectF(j.value("x", 0.0), j.value("y", 0.0), j.value("w", 200.0), j.value("h", 120.0)),
                QString::fromStdString(j.value("comment", std::string()))};
    auto* item = new FrameItem(int(i), d);
    addItem(item);
    frames_.push_back(item);
  }
}

void GraphScene::frameSelection(const QString& title) {
  QRectF box;
  for (const auto& id : selectedNodes()) box = box.united(nodeItem(id)->sceneBoundingRect());
  if (box.isNull()) return;
  box.adjust(-20, -44, 20, 20);
  nlohmann::json md = model_.graph().metadata;
  nlohmann::json frames = framesOf(md);
  frames.push_back({{"title", title.toStdString()}, {"x", box.x()}, {"y", box.y()}, {"w", box.width()}, {"h", box.height()}});
  md["editor"]["frames"] = frames;
  model_.setMetadata(md, "Add frame");
}

void GraphScene::moveFrameGesture(int index, QPointF delta, bool finished) {
  if (index < 0 || std::size_t(index) >= frames_.size()) return;
  const QRectF rect = frames_[std::size_t(index)]->data().rect;
  if (framePositions_.empty())
    for (const auto& [id, item] : nodes_)
      if (rect.contains(item->sceneBoundingRect().center())) framePositions_[id] = item->pos();
  applyingModel_ = true;
  for (const auto& [id, p] : framePositions_) nodes_.at(id)->setPos(p + delta);
  applyingModel_ = false;
  if (!finished) return;
  std::map<std::string, QPointF> to;
  for (const auto& [id, p] : framePositions_) to[id] = p + delta;
  nlohmann::json md = model_.graph().metadata;
  nlohmann::json frames = framesOf(md);
  frames[std::size_t(index)]["x"] = rect.x() + delta.x();
  frames[std::size_t(index)]["y"] = rect.y() + delta.y();
  md["editor"]["frames"] = frames;
  model_.undoStack().beginMacro("Move frame");
  model_.setMetadata(md, "Move frame");
  model_.moveNodes(framePositions_, to);
  model_.undoStack().endMacro();
  framePositions_.clear();
}

void GraphScene::editFrame(int index, const QString& label, const std::function<void(nlohmann::json& frames)>& edit) {
  nlohmann::json md = model_.graph().metadata;
  nlohmann::json frames = framesOf(md);
  if (index < 0 || std::size_t(index) >= frames.size()) return;
  edit(frames);
  md["editor"]["frames"] = frames;
  model_.setMetadata(md, label);
}

void GraphScene::editFrameTitle(int index, const QString& title) {
  editFrame(index, "Rename frame", [&](nlohmann::json& f) { f[std::size_t(index)]["title"] = title.toStdString(); });
}

void GraphScene::editFrameComment(int index, const QString& comment) {
  editFrame(index, "Edit comment", [&](nlohmann::json& f) { f[std::size_t(index)]["comment"] = comment.toStdString(); });
}

void GraphScene::removeFrame(int index) {
  editFrame(index, "Delete frame", [&](nlohmann::json& f) { f.erase(f.begin() + index); });
}

// --- Connection and move gestures --------------------------------------------

PortItem* GraphScene::portAt(QPointF scenePos) const {
  for (QGraphicsItem* i : items(QRectF(scenePos - QPointF(8, 8), QSizeF(16, 16))))
    if (auto* p = dynamic_cast<PortItem*>(i)) return p;
  return nullptr;
}

void GraphScene::beginConnection(PortItem* port, QPointF scenePos) {
  detached_.reset();
  const InputPortSpec* in = port->isInput() ? port->nodeItem()->nodeType().findInput(port->port()) : nullptr;
  if (in && !in->multi) {
    // Dragging from a linked input picks its link up (drop it elsewhere to re-link, in empty space to cut it).
    for (const Link& l : model_.graph().node(port->nodeItem()->id()).inputs)
      if (l.toPort == port->port()) detached_ = l;
    if (detached_) port = nodeItem(detached_->fromNode)->output(detached_->fromPort);
  }
  dragFrom_ = port;
  dragPath_ = addPath(LinkItem::curve(port->anchor(), scenePos), QPen(QColor(240, 240, 240), 2, Qt::DashLine));
  dragPath_->setZValue(100);
  const Graph& g = model_.graph();
  for (const auto& [id, item] : nodes_)
    for (PortItem* p : item->ports()) {
      if (p == port) continue;
      bool ok = false;
      if (port->isInput() != p->isInput()) {
        PortItem* out = port->isInput() ? p : port;
        PortItem* inPort = port->isInput() ? port : p;
        ok = g.checkConnect(out->nodeItem()->id(), out->port(), inPort->nodeItem()->id(), inPort->port()).empty() ||
             (detached_ && inPort->nodeItem()->id() == detached_->toNode && inPort->port() == detached_->toPort);
      }
      p->setDimmed(!ok);
    }
}

void GraphScene::endConnection(QPointF scenePos) {
  PortItem* from = dragFrom_;
  dragFrom_ = nullptr;
  delete dragPath_;
  dragPath_ = nullptr;
  for (const auto& [id, item] : nodes_)
    for (PortItem* p : item->ports()) p->setDimmed(false);
  PortItem* target = portAt(scenePos);
  const std::optional<Link> detached = std::exchange(detached_, std::nullopt);
  if (!target || target == from) {
    if (detached) model_.disconnectLink(*detached);
    return;
  }
  if (target->isInput() == from->isInput()) {
    Q_EMIT message(QString("Cannot connect %1 to %2: both are %3s")
                     .arg(QString::fromStdString(from->port()), QString::fromStdString(target->port()),
                          from->isInput() ? "input" : "output"));
    return;
  }
  PortItem* out = from->isInput() ? target : from;
  PortItem* in = from->isInput() ? from : target;
  if (detached && in->nodeItem()->id() == detached->toNode && in->port() == detached->toPort) return;  // put back
  // Refused drops change nothing (not even an empty undo step) and say why.
  if (std::string why = model_.graph().checkConnect(out->nodeItem()->id(), out->port(), in->nodeItem()->id(), in->port());
      !why.empty()) {
    Q_EMIT message("Connection refused: " + QString::fromStdString(why));
    return;
  }
  if (!detached) {
    model_.connectPorts(out->nodeItem()->id(), out->port(), in->nodeItem()->id(), in->port());
    return;
  }
  model_.undoStack().beginMacro("Reconnect");
  model_.disconnectLink(*detached);
  model_.connectPorts(out->nodeItem()->id(), out->port(), in->nodeItem()->id(), in->port());
  model_.undoStack().endMacro();
}

void GraphScene::mousePressEvent(QGraphicsSceneMouseEvent* e) {
  QGraphicsScene::mousePressEvent(e);
  pressPositions_.clear();
  if (e->button() == Qt::LeftButton && !dragFrom_)
    for (const auto& id : selectedNodes()) pressPositions_[id] = nodeItem(id)->pos();
}

void GraphScene::mouseMoveEvent(QGraphicsSceneMouseEvent* e) {
  if (dragFrom_) {
    const QPointF a = dragFrom_->anchor();
    dragPath_->setPath(dragFrom_->isInput() ? LinkItem::curve(e->scenePos(), a) : LinkItem::curve(a, e->scenePos()));
    return;
  }
  QGraphicsScene::mouseMoveEvent(e);
}

void GraphScene::mouseReleaseEvent(QGraphicsSceneMouseEvent* e) {
  if (dragFrom_) {
    endConnection(e->scenePos());
    return;
  }
  QGraphicsScene::mouseReleaseEvent(e);
  if (pressPositions_.empty()) return;
  std::map<std::string, QPointF> to;
  for (const auto& [id, p] : pressPositions_)
    if (NodeItem* n = nodeItem(id)) to[id] = n->pos();
  const auto from = std::exchange(pressPositions_, {});
  applyingModel_ = true;
  model_.moveNodes(from, to);
  applyingModel_ = false;
}

}  // namespace skg
