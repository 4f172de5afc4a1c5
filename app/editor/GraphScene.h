#pragma once
// The graph as a QGraphicsScene: observes the EditorModel and mirrors it with
// NodeItems and LinkItems; turns mouse gestures (drag a port to connect, drag
// nodes to move them) into model edits. It never edits the Graph itself and
// never computes: statuses and thumbnails come from the CookScheduler.

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>

#include <QGraphicsScene>

#include "graph_runtime/Graph.h"

namespace skg {

class CookScheduler;
class EditorModel;
class FrameItem;
class LinkItem;
class NodeItem;
class PortItem;

class GraphScene : public QGraphicsScene {
  Q_OBJECT
public:
  GraphScene(EditorModel& model, CookScheduler& scheduler, QObject* parent = nullptr);
  ~GraphScene() override;

  EditorModel& model() { return model_; }
  NodeItem* nodeItem(const std::string& id) const;
  std::vector<LinkItem*> linkItems() const;
  std::set<std::string> selectedNodes() const;
  void selectNodes(const std::set<std::string>& ids);

  // A drag from a port: ports it cannot connect to dim until the drop.
  void beginConnection(PortItem* port, QPointF scenePos);
  bool connecting() const { return dragFrom_ != nullptr; }
  // Frames: a titled backdrop around the selected nodes, kept in the graph's metadata.
  void frameSelection(const QString& title);
  void moveFrameGesture(int index, QPointF delta, bool finished);
  void editFrameTitle(int index, const QString& title);
  void editFrameComment(int index, const QString& comment);
  void removeFrame(int index);

  // Draws the node's thumbnail from its current result, on the background
  // pool (called as each result arrives). A request that a newer one for the
  // same node has superseded before it ran is skipped: after a cook delivers
  // proxies and then full results, the pool no longer draws every obsolete
  // proxy picture first while the "proxy" tag waits on the full one.
  void updateThumbnail(const std::string& id);
  int thumbnailsDrawn() const { return thumbnailStats_->drawn; }
  int thumbnailsSkipped() const { return thumbnailStats_->skipped; }

Q_SIGNALS:
  void message(const QString& text);  // why an edit was refused, for the status bar
  void nodeSelectionChanged();
  void nodeOpenRequested(const std::string& id);  // a graph instance double-clicked

protected:
  void mouseMoveEvent(QGraphicsSceneMouseEvent* e) override;
  void mouseReleaseEvent(QGraphicsSceneMouseEvent* e) override;
  void mousePressEvent(QGraphicsSceneMouseEvent* e) override;

private:
  void rebuild();
  // Marks every node whose input files are missing (FileReferences.h); on
  // open, on every parameter edit and when the graph's folder changes.
  void refreshFileProblems();
  // An inner node of an instance ("nose1/grow") computing or failing shows on the instance.
  void showInnerStatus(const std::string& innerId);
  void addNodeItem(const std::string& id);
  void removeNodeItem(const std::string& id);
  void addLinkItem(const Link& link);
  void removeLinkItem(const Link& link);
  void syncPosition(const std::string& id);
  void rebuildFrames();
  void editFrame(int index, const QString& label, const std::function<void(nlohmann::json& frames)>& edit);
  void endConnection(QPointF scenePos);
  PortItem* portAt(QPointF scenePos) const;

  EditorModel& model_;
  CookScheduler& scheduler_;
  std::map<std::string, NodeItem*> nodes_;
  // The latest thumbnail request per node, shared with the pool's tasks.
  std::map<std::string, std::shared_ptr<std::atomic<int>>> thumbnailTickets_;
  struct ThumbnailStats {
    std::atomic<int> drawn{0}, skipped{0};
  };
  std::shared_ptr<ThumbnailStats> thumbnailStats_ = std::make_shared<ThumbnailStats>();
  std::vector<LinkItem*> links_;
  std::vector<FrameItem*> frames_;
  // Connection drag
  PortItem* dragFrom_ = nullptr;
  std::optional<Link> detached_;  // a link picked up from an input by the drag
  QGraphicsPathItem* dragPath_ = nullptr;
  // Node move gesture
  std::map<std::string, QPointF> pressPositions_;
  std::map<std::string, QPointF> framePositions_;  // nodes carried by a frame drag
  bool applyingModel_ = false;
};

}  // namespace skg
