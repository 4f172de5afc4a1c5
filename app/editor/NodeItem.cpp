#include "NodeItem.h"

#include "graph_runtime/GraphInstance.h"

#include "graph_runtime/Bypass.h"

#include <QGraphicsScene>
#include <QGraphicsSceneMouseEvent>
#include <QPainter>
#include <QStyleOptionGraphicsItem>
#include <QToolTip>

#include "EditorStyle.h"
#include "GraphScene.h"
#include "ValueDisplay.h"

namespace skg {

namespace {
constexpr double kHeader = 22, kPortRow = 16, kThumb = 64, kPad = 6;
}  // namespace

PortItem::PortItem(NodeItem* node, std::string port, bool isInput, std::vector<ValueType> types, bool multi)
    : QGraphicsItem(node), node_(node), port_(std::move(port)), isInput_(isInput), types_(std::move(types)), multi_(multi) {
  setAcceptHoverEvents(true);
  setCursor(Qt::CrossCursor);
  QString tip = QString::fromStdString(port_) + " (";
  for (std::size_t i = 0; i < types_.size(); ++i)
    tip += (i ? " | " : "") + QString::fromStdString(std::string(valueTypeName(types_[i])));
  setToolTip(tip + (multi_ ? ", several links" : "") + ")");
}

QRectF PortItem::boundingRect() const { return {-kRadius - 2, -kRadius - 2, 2 * kRadius + 4, 2 * kRadius + 4}; }

void PortItem::paint(QPainter* p, const QStyleOptionGraphicsItem* o, QWidget*) {
  if (o->levelOfDetailFromTransform(p->worldTransform()) < 0.3) return;  // too small to aim at
  QColor c = valueTypeColor(types_.front());
  if (dimmed_) c = c.darker(300);
  p->setRenderHint(QPainter::Antialiasing);
  p->setPen(QPen(highlighted_ ? Qt::white : QColor(20, 20, 20), highlighted_ ? 2.5 : 1.2));
  p->setBrush(c);
  if (multi_) p->drawRoundedRect(QRectF(-kRadius, -kRadius, 2 * kRadius, 2 * kRadius), 2, 2);
  else p->drawEllipse(QPointF(0, 0), kRadius, kRadius);
}

void PortItem::setDimmed(bool d) {
  if (d == dimmed_) return;
  dimmed_ = d;
  update();
}

void PortItem::setHighlighted(bool h) {
  if (h == highlighted_) return;
  highlighted_ = h;
  update();
}

void PortItem::mousePressEvent(QGraphicsSceneMouseEvent* e) {
  if (e->button() != Qt::LeftButton) return QGraphicsItem::mousePressEvent(e);
  if (auto* s = dynamic_cast<GraphScene*>(scene())) s->beginConnection(this, e->scenePos());
  e->accept();
}

void PortItem::hoverEnterEvent(QGraphicsSceneHoverEvent*) { setHighlighted(true); }
void PortItem::hoverLeaveEvent(QGraphicsSceneHoverEvent*) { setHighlighted(false); }

void NodeItem::setBypassed(bool on) {
  if (bypassed_ == on) return;
  bypassed_ = on;
  setOpacity(on ? 0.8 : 1.0);
  update();
}

NodeItem::NodeItem(const GraphNode& node) : id_(node.id), type_(node.type), bypassed_(node.bypassed) {
  if (node.instance) instanceLabel_ = QString("⊞ %1 · r%2").arg(QString::fromStdString(node.instance->preset)).arg(node.instance->revision);
  setFlags(ItemIsMovable | ItemIsSelectable | ItemSendsGeometryChanges);
  setDetailed(true);
  const auto& t = *node.type;
  thumbnailOutput_ = skg::thumbnailOutput(t);
  const std::size_t rows = std::max(t.inputs.size(), t.outputs.size());
  bodyTop_ = kHeader + kPad + rows * kPortRow;
  height_ = bodyTop_ + (thumbnailOutput_ >= 0 ? kThumb + kPad : 0) + 10;
  for (std::size_t i = 0; i < t.inputs.size(); ++i) {
    auto* p = new PortItem(this, t.inputs[i].name, true, t.inputs[i].accepts, t.inputs[i].multi);
    p->setPos(0, kHeader + kPad + kPortRow * (i + 0.5));
    ports_.push_back(p);
  }
  for (std::size_t i = 0; i < t.outputs.size(); ++i) {
    auto* p = new PortItem(this, t.outputs[i].name, false, {t.outputs[i].type}, false);
    p->setPos(width_, kHeader + kPad + kPortRow * (i + 0.5));
    ports_.push_back(p);
  }
  updateToolTip();
}

QRectF NodeItem::boundingRect() const { return {-2, -2, width_ + 4, height_ + 4}; }

PortItem* NodeItem::input(const std::string& port) const {
  for (PortItem* p : ports_)
    if (p->isInput() && p->port() == port) return p;
  return nullptr;
}

PortItem* NodeItem::output(const std::string& port) const {
  for (PortItem* p : ports_)
    if (!p->isInput() && p->port() == port) return p;
  return nullptr;
}

void NodeItem::paint(QPainter* p, const QStyleOptionGraphicsItem* o, QWidget*) {
  const QRectF body(0, 0, width_, height_);
  if (o->levelOfDetailFromTransform(p->worldTransform()) < 0.3) {
    // Zoomed far out (a whole large graph): blocks in their category colour, with the status.
    p->fillRect(body, isSelected() ? QColor(255, 200, 60) : QColor(48, 48, 52));
    p->fillRect(QRectF(0, 0, width_, kHeader), status_.state == NodeState::Error || !fileProblem_.isEmpty() ? nodeStateColor(NodeState::Error)
                                                                                                           : categoryColor(type_->category));
    return;
  }
  p->setRenderHint(QPainter::Antialiasing);
  const QColor frame = isSelected() ? QColor(255, 200, 60) : !fileProblem_.isEmpty() ? nodeStateColor(NodeState::Error) : QColor(15, 15, 15);
  p->setPen(QPen(frame, isSelected() || !fileProblem_.isEmpty() ? 2.5 : 1.0));
  p->setBrush(QColor(48, 48, 52));
  p->drawRoundedRect(body, 5, 5);
  // Header
  QPainterPath header;
  header.addRoundedRect(QRectF(0, 0, width_, kHeader), 5, 5);
  p->fillPath(header, bypassed_ ? QColor(95, 95, 100) : categoryColor(type_->category));
  p->setPen(Qt::white);
  QFont f = p->font();
  f.setBold(true);
  f.setPointSizeF(8.5);
  p->setFont(f);
  p->drawText(QRectF(8, 0, width_ - 30, kHeader), Qt::AlignVCenter | Qt::AlignLeft,
              p->fontMetrics().elidedText(QString::fromStdString(id_), Qt::ElideRight, int(width_ - 34)));
  // Status badge
  p->setPen(QPen(QColor(20, 20, 20), 1));
  p->setBrush(nodeStateColor(status_.state));
  p->drawEllipse(QPointF(width_ - 12, kHeader / 2), 5, 5);
  // Port labels
  f.setBold(false);
  f.setPointSizeF(7.5);
  p->setFont(f);
  p->setPen(QColor(210, 210, 210));
  for (const PortItem* port : ports_) {
    const QPointF at = port->pos();
    const QRectF r = port->isInput() ? QRectF(at.x() + 10, at.y() - 8, width_ / 2, 16)
                                     : QRectF(at.x() - width_ / 2 - 10, at.y() - 8, width_ / 2, 16);
    p->drawText(r, Qt::AlignVCenter | (port->isInput() ? Qt::AlignLeft : Qt::AlignRight), QString::fromStdString(port->port()));
  }
  // Type name and thumbnail
  p->setPen(QColor(150, 150, 150));
  if (thumbnailOutput_ >= 0) {
    const QRectF box((width_ - kThumb * 1.6) / 2, bodyTop_, kThumb * 1.6, kThumb);
    p->fillRect(box, QColor(30, 30, 32));
    if (!thumbnail_.isNull()) {
      QSizeF s = thumbnail_.size();
      s.scale(box.size(), Qt::KeepAspectRatio);
      p->drawImage(QRectF(box.center() - QPointF(s.width() / 2, s.height() / 2), s), thumbnail_);
      if (thumbnailProxy_) {  // a quarter-resolution proxy until the full result arrives
        p->setPen(QColor(240, 190, 40));
        p->drawText(box.adjusted(3, 1, -3, -1), Qt::AlignTop | Qt::AlignRight, "proxy");
        p->setPen(QColor(150, 150, 150));
      }
    }
  }
  if (bypassed_) {
    // Where each output's value comes from: its passed-through input.
    const std::vector<std::string> through = bypassInputs(*type_);
    p->setPen(QPen(QColor(235, 200, 90), 1.5, Qt::DashLine));
    for (std::size_t k = 0; k < through.size() && k < type_->outputs.size(); ++k) {
      const PortItem *in = input(through[k]), *out = output(type_->outputs[k].name);
      if (in && out) p->drawLine(in->pos() + QPointF(6, 0), out->pos() - QPointF(6, 0));
    }
    p->setPen(QColor(235, 200, 90));
    p->drawText(QRectF(6, height_ - 14, width_ - 12, 12), Qt::AlignCenter, "bypassed · " + QString::fromStdString(type_->name));
  } else if (fileProblem_.isEmpty() && isInstance()) {
    p->setPen(updateAvailable_ ? QColor(245, 160, 50) : QColor(120, 200, 215));
    p->drawText(QRectF(6, height_ - 14, width_ - 12, 12), Qt::AlignCenter,
                p->fontMetrics().elidedText(instanceLabel_ + (updateAvailable_ ? " · update ↻" : ""), Qt::ElideMiddle, int(width_ - 12)));
  } else if (fileProblem_.isEmpty()) {
    p->drawText(QRectF(6, height_ - 14, width_ - 12, 12), Qt::AlignCenter, QString::fromStdString(type_->name));
  } else {  // a missing input file, where the type name is (the type stays in the tooltip)
    p->setPen(nodeStateColor(NodeState::Error).lighter(140));
    p->drawText(QRectF(6, height_ - 14, width_ - 12, 12), Qt::AlignCenter,
                p->fontMetrics().elidedText("⚠ " + (fileProblemLabel_.isEmpty() ? fileProblem_ : fileProblemLabel_), Qt::ElideMiddle,
                                            int(width_ - 12)));
  }
  // Progress bar while computing
  if (status_.state == NodeState::Computing) {
    const QRectF bar(4, kHeader + 1, width_ - 8, 3);
    p->fillRect(bar, QColor(20, 20, 20));
    p->fillRect(QRectF(bar.left(), bar.top(), bar.width() * std::clamp(status_.progress, 0.0, 1.0), bar.height()),
                nodeStateColor(NodeState::Computing));
  }
}

void NodeItem::setDetailed(bool detailed) {
  // Detailed nodes redraw from a cached picture while the view pans and
  // zooms; far out they are two rectangles, cheaper to draw than to scale a
  // picture: together what keeps a 500-node graph fluid on a software rasteriser.
  setCacheMode(detailed ? ItemCoordinateCache : NoCache);
}

void NodeItem::setStatus(const NodeStatus& status) {
  const bool changed = status.state != status_.state || status.progress != status_.progress || status.message != status_.message;
  status_ = status;
  if (!changed) return;
  updateToolTip();
  update();
}

void NodeItem::setFileProblem(const QString& text, const QString& label) {
  if (text == fileProblem_ && label == fileProblemLabel_) return;
  fileProblem_ = text;
  fileProblemLabel_ = label;
  updateToolTip();
  update();
}

void NodeItem::setUpdateAvailable(bool on) {
  if (updateAvailable_ == on) return;
  updateAvailable_ = on;
  updateToolTip();
  update();
}

void NodeItem::mouseDoubleClickEvent(QGraphicsSceneMouseEvent* e) {
  if (isInstance()) Q_EMIT openRequested(id_);
  QGraphicsObject::mouseDoubleClickEvent(e);
}

void NodeItem::setThumbnail(const QImage& image, bool proxy) {
  thumbnail_ = image;
  thumbnailProxy_ = proxy;
  update();
}

void NodeItem::updateToolTip() {
  QString tip = QString("<b>%1</b> (%2)<br>%3").arg(QString::fromStdString(id_), QString::fromStdString(type_->name),
                                                    QString::fromStdString(type_->doc).toHtmlEscaped());
  tip += "<br>status: " + QString::fromStdString(std::string(nodeStateName(status_.state)));
  if (status_.state == NodeState::Computing) tip += QString(" %1 %").arg(int(status_.progress * 100));
  if (status_.state == NodeState::Clean && status_.seconds > 0) tip += QString(" (%1 s)").arg(status_.seconds, 0, 'f', 2);
  if (!status_.message.empty()) tip += "<br><span style='color:#e44'>" + QString::fromStdString(status_.message).toHtmlEscaped() + "</span>";
  if (isInstance())
    tip += "<br>graph instance " + instanceLabel_.toHtmlEscaped() + ": double-click to open it" +
           (updateAvailable_ ? "<br><span style='color:#f5a032'>its preset has changed: right-click, Update from preset</span>" : QString());
  if (!fileProblem_.isEmpty()) tip += "<br><span style='color:#e44'>" + fileProblem_.toHtmlEscaped().replace('\n', "<br>") + "</span>";
  setToolTip(tip);
}

QVariant NodeItem::itemChange(GraphicsItemChange change, const QVariant& value) {
  if (change == ItemPositionHasChanged) Q_EMIT moved();
  return QGraphicsObject::itemChange(change, value);
}

}  // namespace skg
