#pragma once
// One node in the graph view: a header coloured by category, typed ports,
// a status badge (clean, dirty, computing with progress, error with the
// message on hover) and a thumbnail of its first picture output. Items only
// draw; edits go to the EditorModel through the GraphScene.

#include <QGraphicsObject>
#include <QImage>

#include "graph_runtime/Graph.h"
#include "graph_runtime/NodeStatus.h"

namespace skg {

class NodeItem;

class PortItem : public QGraphicsItem {
public:
  PortItem(NodeItem* node, std::string port, bool isInput, std::vector<ValueType> types, bool multi);
  QRectF boundingRect() const override;
  void paint(QPainter* p, const QStyleOptionGraphicsItem*, QWidget*) override;

  NodeItem* nodeItem() const { return node_; }
  const std::string& port() const { return port_; }
  bool isInput() const { return isInput_; }
  const std::vector<ValueType>& types() const { return types_; }
  QPointF anchor() const { return scenePos(); }  // where links attach
  void setDimmed(bool d);
  void setHighlighted(bool h);
  static constexpr double kRadius = 6.0;

protected:
  void mousePressEvent(QGraphicsSceneMouseEvent* e) override;
  void hoverEnterEvent(QGraphicsSceneHoverEvent* e) override;
  void hoverLeaveEvent(QGraphicsSceneHoverEvent* e) override;

private:
  NodeItem* node_;
  std::string port_;
  bool isInput_;
  std::vector<ValueType> types_;
  bool multi_;
  bool dimmed_ = false, highlighted_ = false;
};

class NodeItem : public QGraphicsObject {
  Q_OBJECT
public:
  NodeItem(const GraphNode& node);
  QRectF boundingRect() const override;
  void paint(QPainter* p, const QStyleOptionGraphicsItem*, QWidget*) override;

  const std::string& id() const { return id_; }
  const NodeTypeInfo& nodeType() const { return *type_; }
  PortItem* input(const std::string& port) const;
  PortItem* output(const std::string& port) const;
  const std::vector<PortItem*>& ports() const { return ports_; }

  void setStatus(const NodeStatus& status);
  void setDetailed(bool detailed);  // false when zoomed far out (see paint())
  const NodeStatus& status() const { return status_; }
  void setThumbnail(const QImage& image, bool proxy = false);
  // Input files it names that are not there (FileReferences.h), one per
  // line, shown from the moment the graph opens: a red frame, `label` (a
  // short form) in red where the type name is, the whole text in the
  // tooltip. Empty: none.
  void setFileProblem(const QString& text, const QString& label = {});
  // Drawn bypassed: a greyed header, "bypassed" over the type name, a line
  // from each passed-through input to its output (Bypass.h).
  void setBypassed(bool on);
  bool bypassed() const { return bypassed_; }
  // A graph instance shows its preset and revision where the type name is;
  // when that preset has changed since, "update" in orange (InstanceActions.h).
  bool isInstance() const { return !instanceLabel_.isEmpty(); }
  void setUpdateAvailable(bool on);
  bool updateAvailable() const { return updateAvailable_; }
  const QString& fileProblem() const { return fileProblem_; }
  bool hasThumbnail() const { return !thumbnail_.isNull(); }
  // The output its thumbnail shows (see skg::thumbnailOutput in ValueDisplay.h), or -1.
  int thumbnailOutput() const { return thumbnailOutput_; }

Q_SIGNALS:
  void moved();
  void openRequested(const std::string& id);  // double-click: open what is inside (an instance)

protected:
  void mouseDoubleClickEvent(QGraphicsSceneMouseEvent* e) override;
  QVariant itemChange(GraphicsItemChange change, const QVariant& value) override;

private:
  void updateToolTip();
  std::string id_;
  const NodeTypeInfo* type_;
  std::vector<PortItem*> ports_;
  NodeStatus status_;
  QString fileProblem_, fileProblemLabel_;
  QImage thumbnail_;
  bool thumbnailProxy_ = false;
  QString instanceLabel_;
  bool updateAvailable_ = false;
  bool bypassed_ = false;
  int thumbnailOutput_ = -1;
  double width_ = 170, height_ = 0, bodyTop_ = 0;
};

}  // namespace skg
