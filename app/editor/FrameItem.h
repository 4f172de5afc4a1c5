#pragma once
// A frame: a titled backdrop grouping nodes, with an optional comment. Kept
// in the graph's metadata ("editor.frames"), so it is saved, undone and
// copied like anything else. Dragging its title bar moves it with the nodes
// inside; double-clicking the title renames it, the body edits the comment.

#include <QGraphicsObject>

namespace skg {

struct FrameData {
  QString title;
  QRectF rect;
  QString comment;  // free text shown in the frame's body
};

class FrameItem : public QGraphicsObject {
  Q_OBJECT
public:
  FrameItem(int index, FrameData data);
  QRectF boundingRect() const override;
  void paint(QPainter* p, const QStyleOptionGraphicsItem*, QWidget*) override;
  int index() const { return index_; }
  const FrameData& data() const { return data_; }

protected:
  void mousePressEvent(QGraphicsSceneMouseEvent* e) override;
  void mouseMoveEvent(QGraphicsSceneMouseEvent* e) override;
  void mouseReleaseEvent(QGraphicsSceneMouseEvent* e) override;
  void mouseDoubleClickEvent(QGraphicsSceneMouseEvent* e) override;

private:
  int index_;
  FrameData data_;
  QPointF pressScene_;
  bool dragging_ = false;
};

}  // namespace skg
