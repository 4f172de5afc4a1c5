#include "LinkItem.h"

#include <QPen>

#include "EditorStyle.h"
#include "NodeItem.h"

namespace skg {

LinkItem::LinkItem(const Link& link, PortItem* from, PortItem* to) : link_(link), from_(from), to_(to) {
  setZValue(-1);
  setFlag(ItemIsSelectable);
  QColor c = valueTypeColor(from->types().front());
  setPen(QPen(c, 2.0));
  setToolTip(QString("%1.%2 → %3.%4%5")
                 .arg(QString::fromStdString(link.fromNode), QString::fromStdString(link.fromPort),
                      QString::fromStdString(link.toNode), QString::fromStdString(link.toPort),
                      link.key.empty() ? QString() : QString(" [%1]").arg(QString::fromStdString(link.key))));
  updatePath();
}

QPainterPath LinkItem::curve(QPointF a, QPointF b) {
  QPainterPath path(a);
  const double dx = std::max(40.0, std::abs(b.x() - a.x()) * 0.5);
  path.cubicTo(a + QPointF(dx, 0), b - QPointF(dx, 0), b);
  return path;
}

void LinkItem::updatePath() { setPath(curve(from_->anchor(), to_->anchor())); }

}  // namespace skg
