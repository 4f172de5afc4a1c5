#include "GraphView.h"

#include <QContextMenuEvent>
#include <QKeyEvent>
#include <QPainter>
#include <QScrollBar>
#include <QWheelEvent>

#include "GraphScene.h"
#include "NodeItem.h"
#include "NodePalette.h"

namespace skg {

Minimap::Minimap(QGraphicsScene* scene, QGraphicsView* main) : QWidget(main), scene_(scene), main_(main) {
  setObjectName("minimap");
  setToolTip("Minimap: click or drag to move the view");
  resize(200, 130);
  timer_.setSingleShot(true);
  timer_.setInterval(250);
  connect(&timer_, &QTimer::timeout, this, &Minimap::renderPicture);
}

void Minimap::refit() {
  if (!timer_.isActive()) timer_.start();
}

void Minimap::renderPicture() {
  QRectF r;
  for (QGraphicsItem* i : scene_->items())
    if (!i->parentItem()) r = r.united(i->sceneBoundingRect());
  sceneRect_ = r.adjusted(-100, -100, 100, 100);
  QSizeF s = sceneRect_.size();
  s.scale(size(), Qt::KeepAspectRatio);
  target_ = QRectF(QPointF((width() - s.width()) / 2, (height() - s.height()) / 2), s);
  picture_ = QPixmap(size());
  picture_.fill(QColor(24, 24, 28));
  QPainter p(&picture_);
  scene_->render(&p, target_, sceneRect_);
  update();
}

QPointF Minimap::toScene(QPointF w) const {
  if (target_.isEmpty()) return {};
  return sceneRect_.topLeft() + QPointF((w.x() - target_.left()) / target_.width() * sceneRect_.width(),
                                        (w.y() - target_.top()) / target_.height() * sceneRect_.height());
}

void Minimap::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.drawPixmap(0, 0, picture_);
  p.setPen(QColor(90, 90, 100));
  p.drawRect(rect().adjusted(0, 0, -1, -1));
  if (target_.isEmpty()) return;
  const QRectF v = main_->mapToScene(main_->viewport()->rect()).boundingRect();
  auto map = [&](QPointF sp) {
    return target_.topLeft() + QPointF((sp.x() - sceneRect_.left()) / sceneRect_.width() * target_.width(),
                                       (sp.y() - sceneRect_.top()) / sceneRect_.height() * target_.height());
  };
  p.setPen(QPen(QColor(255, 200, 60), 1));
  p.setBrush(QColor(255, 200, 60, 40));
  p.drawRect(QRectF(map(v.topLeft()), map(v.bottomRight())).intersected(QRectF(rect())));
}

void Minimap::mousePressEvent(QMouseEvent* e) { main_->centerOn(toScene(e->position())); }
void Minimap::mouseMoveEvent(QMouseEvent* e) {
  if (e->buttons() & Qt::LeftButton) main_->centerOn(toScene(e->position()));
}

GraphView::GraphView(GraphScene* scene, NodePalette* palette, QWidget* parent)
    : QGraphicsView(scene, parent), scene_(scene), palette_(palette) {
  setObjectName("graphView");
  setRenderHint(QPainter::Antialiasing);
  setDragMode(QGraphicsView::RubberBandDrag);
  setTransformationAnchor(QGraphicsView::NoAnchor);
  setViewportUpdateMode(QGraphicsView::SmartViewportUpdate);
  setOptimizationFlags(QGraphicsView::DontSavePainterState | QGraphicsView::DontAdjustForAntialiasing);
  setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  setSceneRect(-1e6, -1e6, 2e6, 2e6);  // pan freely beyond the nodes
  setFocusPolicy(Qt::StrongFocus);
  minimap_ = new Minimap(scene, this);
  connect(palette_, &NodePalette::typeChosen, this, [this](const QString& t) { Q_EMIT addNodeRequested(t, paletteAt_); });
  connect(scene, &QGraphicsScene::changed, minimap_, [this] { minimap_->refit(); });
}

void GraphView::fitRect(QRectF r) {
  if (r.isNull()) return;
  r.adjust(-40, -40, 40, 40);
  fitInView(r, Qt::KeepAspectRatio);
  updateDetail();
  if (zoom() > 1.5) {  // a single small node is not blown up
    const QPointF c = r.center();
    setTransform(QTransform::fromScale(1.5, 1.5));
    centerOn(c);
  }
  minimap_->update();
}

void GraphView::updateDetail() {
  const bool detailed = zoom() >= 0.3;
  if (detailed == detailed_) return;
  detailed_ = detailed;
  setRenderHint(QPainter::Antialiasing, detailed);
  for (QGraphicsItem* i : scene()->items())
    if (auto* n = dynamic_cast<NodeItem*>(i)) n->setDetailed(detailed);
}

void GraphView::frameAll() {
  QRectF r;
  for (QGraphicsItem* i : scene()->items())
    if (dynamic_cast<NodeItem*>(i)) r = r.united(i->sceneBoundingRect());
  fitRect(r);
}

void GraphView::frameSelected() {
  QRectF r;
  for (QGraphicsItem* i : scene()->selectedItems()) r = r.united(i->sceneBoundingRect());
  if (r.isNull()) return frameAll();
  fitRect(r);
}

void GraphView::zoomBy(double factor, QPointF viewPos) {
  const double z = zoom();
  factor = std::clamp(z * factor, 0.05, 4.0) / z;
  const QPointF before = mapToScene(viewPos.toPoint());
  scale(factor, factor);
  updateDetail();
  const QPointF after = mapToScene(viewPos.toPoint());
  translate(after.x() - before.x(), after.y() - before.y());
  minimap_->update();
}

void GraphView::openPalette() {
  const QPoint local = mapFromGlobal(QCursor::pos());
  const QPoint at = rect().contains(local) ? local : rect().center();
  paletteAt_ = mapToScene(at);
  palette_->popup(mapToGlobal(at));
}

void GraphView::wheelEvent(QWheelEvent* e) {
  zoomBy(std::pow(1.0015, e->angleDelta().y()), e->position());
  e->accept();
}

void GraphView::mousePressEvent(QMouseEvent* e) {
  if (e->button() == Qt::MiddleButton || (e->button() == Qt::LeftButton && e->modifiers() & Qt::AltModifier)) {
    panning_ = true;
    panFrom_ = e->pos();
    setCursor(Qt::ClosedHandCursor);
    e->accept();
    return;
  }
  QGraphicsView::mousePressEvent(e);
}

void GraphView::mouseMoveEvent(QMouseEvent* e) {
  if (panning_) {
    const QPointF d = (mapToScene(e->pos()) - mapToScene(panFrom_));
    panFrom_ = e->pos();
    translate(d.x(), d.y());
    minimap_->update();
    e->accept();
    return;
  }
  QGraphicsView::mouseMoveEvent(e);
}

void GraphView::mouseReleaseEvent(QMouseEvent* e) {
  if (panning_) {
    panning_ = false;
    unsetCursor();
    e->accept();
    return;
  }
  QGraphicsView::mouseReleaseEvent(e);
}

void GraphView::keyPressEvent(QKeyEvent* e) {
  switch (e->key()) {
    case Qt::Key_Tab:
    case Qt::Key_Space:
      openPalette();
      return;
    case Qt::Key_F:
      frameSelected();
      return;
    case Qt::Key_F2:
      Q_EMIT renameRequested();
      return;
    case Qt::Key_L:
      if (e->modifiers() == Qt::NoModifier) {
        Q_EMIT autoLayoutRequested();
        return;
      }
      break;
    case Qt::Key_B:
      if (e->modifiers() == Qt::NoModifier) {
        Q_EMIT bypassRequested();
        return;
      }
      break;
    case Qt::Key_A:
    case Qt::Key_Home:
      if (e->modifiers() == Qt::NoModifier) {
        frameAll();
        return;
      }
      break;
    default:
      break;
  }
  QGraphicsView::keyPressEvent(e);
}

void GraphView::contextMenuEvent(QContextMenuEvent* e) {
  if (scene_->connecting()) return;
  Q_EMIT contextMenuRequested(e->globalPos(), mapToScene(e->pos()));
}

void GraphView::resizeEvent(QResizeEvent* e) {
  QGraphicsView::resizeEvent(e);
  minimap_->move(width() - minimap_->width() - 8, height() - minimap_->height() - 8);
  minimap_->refit();
}

void GraphView::scrollContentsBy(int dx, int dy) {
  QGraphicsView::scrollContentsBy(dx, dy);
  minimap_->update();
}

void GraphView::drawBackground(QPainter* p, const QRectF& rect) {
  QGraphicsView::drawBackground(p, rect);
  if (zoom() < 0.35) return;  // the grid would be noise when zoomed far out
  const double step = 40;
  p->setPen(QPen(QColor(46, 46, 52), 0));
  const double left = std::floor(rect.left() / step) * step, top = std::floor(rect.top() / step) * step;
  QVector<QLineF> lines;
  for (double x = left; x < rect.right(); x += step) lines.append(QLineF(x, rect.top(), x, rect.bottom()));
  for (double y = top; y < rect.bottom(); y += step) lines.append(QLineF(rect.left(), y, rect.right(), y));
  p->drawLines(lines);
}

}  // namespace skg
