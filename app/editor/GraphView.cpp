#include "GraphView.h"

#include <QContextMenuEvent>
#include <QKeyEvent>
#include <QScrollBar>
#include <QWheelEvent>

#include "GraphScene.h"
#include "NodeItem.h"
#include "NodePalette.h"

namespace skg {

Minimap::Minimap(QGraphicsScene* scene, QGraphicsView* main) : QGraphicsView(scene, main), main_(main) {
  setObjectName("minimap");
  setInteractive(false);
  setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  setFrameStyle(QFrame::Box);
  setRenderHint(QPainter::Antialiasing, false);
  setToolTip("Minimap: click or drag to move the view");
  resize(200, 130);
}

void Minimap::refit() {
  QRectF r = scene()->itemsBoundingRect().adjusted(-100, -100, 100, 100);
  fitInView(r, Qt::KeepAspectRatio);
  viewport()->update();
}

void Minimap::drawForeground(QPainter* p, const QRectF&) {
  const QRectF visible = main_->mapToScene(main_->viewport()->rect()).boundingRect();
  p->setPen(QPen(QColor(255, 200, 60), 0));
  p->setBrush(QColor(255, 200, 60, 40));
  p->drawRect(visible);
}

void Minimap::mousePressEvent(QMouseEvent* e) { main_->centerOn(mapToScene(e->pos())); }
void Minimap::mouseMoveEvent(QMouseEvent* e) {
  if (e->buttons() & Qt::LeftButton) main_->centerOn(mapToScene(e->pos()));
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
  if (zoom() > 1.5) {  // a single small node is not blown up
    const QPointF c = r.center();
    setTransform(QTransform::fromScale(1.5, 1.5));
    centerOn(c);
  }
  minimap_->viewport()->update();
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
  const QPointF after = mapToScene(viewPos.toPoint());
  translate(after.x() - before.x(), after.y() - before.y());
  minimap_->viewport()->update();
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
    minimap_->viewport()->update();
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
  minimap_->viewport()->update();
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
