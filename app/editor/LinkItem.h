#pragma once
// A link drawn as a cubic curve from an output port to an input port,
// coloured by the value type it carries.

#include <QGraphicsPathItem>

#include "graph_runtime/Graph.h"

namespace skg {

class PortItem;

class LinkItem : public QGraphicsPathItem {
public:
  LinkItem(const Link& link, PortItem* from, PortItem* to);
  const Link& link() const { return link_; }
  PortItem* from() const { return from_; }
  PortItem* to() const { return to_; }
  void updatePath();
  static QPainterPath curve(QPointF a, QPointF b);

private:
  Link link_;
  PortItem* from_;
  PortItem* to_;
};

}  // namespace skg
