#include "FrameItem.h"

#include <QGraphicsSceneMouseEvent>
#include <QInputDialog>
#include <QPainter>

#include "GraphScene.h"

namespace skg {

namespace {
constexpr double kTitle = 24;
}

FrameItem::FrameItem(int index, FrameData data) : index_(index), data_(std::move(data)) {
  setZValue(-10);
  setPos(data_.rect.topLeft());
  setToolTip("Frame: drag the title bar to move it with its nodes; double-click the title to rename it, the body to edit its comment");
}

QRectF FrameItem::boundingRect() const { return {0, 0, data_.rect.width(), data_.rect.height()}; }

void FrameItem::paint(QPainter* p, const QStyleOptionGraphicsItem*, QWidget*) {
  const QRectF r = boundingRect();
  p->setPen(QPen(QColor(120, 120, 140), 1));
  p->setBrush(QColor(70, 70, 90, 90));
  p->drawRoundedRect(r, 6, 6);
  p->fillRect(QRectF(0, 0, r.width(), kTitle), QColor(80, 80, 110, 160));
  p->setPen(Qt::white);
  QFont f = p->font();
  f.setPointSizeF(10);
  f.setBold(true);
  p->setFont(f);
  p->drawText(QRectF(8, 0, r.width() - 16, kTitle), Qt::AlignVCenter | Qt::AlignLeft, data_.title);
  if (!data_.comment.isEmpty()) {
    f.setBold(false);
    f.setPointSizeF(9);
    p->setFont(f);
    p->setPen(QColor(210, 210, 225));
    p->drawText(QRectF(8, kTitle + 4, r.width() - 16, r.height() - kTitle - 8), Qt::AlignLeft | Qt::AlignTop | Qt::TextWordWrap,
                data_.comment);
  }
}

void FrameItem::mousePressEvent(QGraphicsSceneMouseEvent* e) {
  if (e->button() != Qt::LeftButton || e->pos().y() > kTitle) return e->ignore();  // the body lets clicks through to rubber-band
  dragging_ = true;
  pressScene_ = e->scenePos();
  e->accept();
}

void FrameItem::mouseMoveEvent(QGraphicsSceneMouseEvent* e) {
  if (!dragging_) return;
  if (auto* s = dynamic_cast<GraphScene*>(scene())) s->moveFrameGesture(index_, e->scenePos() - pressScene_, false);
  setPos(data_.rect.topLeft() + (e->scenePos() - pressScene_));
}

void FrameItem::mouseReleaseEvent(QGraphicsSceneMouseEvent* e) {
  if (!dragging_) return;
  dragging_ = false;
  if (auto* s = dynamic_cast<GraphScene*>(scene())) s->moveFrameGesture(index_, e->scenePos() - pressScene_, true);
}

void FrameItem::mouseDoubleClickEvent(QGraphicsSceneMouseEvent* e) {
  if (e->pos().y() > kTitle) {
    bool ok = false;
    const QString text = QInputDialog::getMultiLineText(nullptr, "Frame", "Comment:", data_.comment, &ok);
    if (ok)
      if (auto* s = dynamic_cast<GraphScene*>(scene())) s->editFrameComment(index_, text);
    return;
  }
  bool ok = false;
  const QString title = QInputDialog::getText(nullptr, "Frame", "Title:", QLineEdit::Normal, data_.title, &ok);
  if (ok)
    if (auto* s = dynamic_cast<GraphScene*>(scene())) s->editFrameTitle(index_, title);
}

}  // namespace skg
