#pragma once
// The graph view: zoom (wheel, about the cursor), pan (middle drag, or
// Alt + left drag), rubber-band selection, frame selected (F) and frame all
// (A / Home), the Tab palette, context menus, and a minimap in the corner
// for large graphs. Editing shortcuts (delete, duplicate, copy/paste) are
// the MainWindow's actions; the view only navigates and asks.

#include <QGraphicsView>
#include <QPixmap>
#include <QTimer>

namespace skg {

class GraphScene;
class NodePalette;

// The minimap: the whole graph rendered into a picture (again only when the
// scene changes, a little later), with the visible area drawn over it, so
// panning a large graph never repaints it node by node.
class Minimap : public QWidget {
  Q_OBJECT
public:
  Minimap(QGraphicsScene* scene, QGraphicsView* main);
  void refit();  // schedules a new picture

protected:
  void paintEvent(QPaintEvent*) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;

private:
  void renderPicture();
  QPointF toScene(QPointF widgetPos) const;
  QGraphicsScene* scene_;
  QGraphicsView* main_;
  QPixmap picture_;
  QRectF sceneRect_;  // what the picture shows
  QRectF target_;     // where in the widget
  QTimer timer_;
};

class GraphView : public QGraphicsView {
  Q_OBJECT
public:
  GraphView(GraphScene* scene, NodePalette* palette, QWidget* parent = nullptr);
  GraphScene* graphScene() const { return scene_; }
  void frameAll();
  void frameSelected();
  void zoomBy(double factor, QPointF viewPos);
  double zoom() const { return transform().m11(); }
  void openPalette();
  QPointF paletteScenePos() const { return paletteAt_; }
  Minimap* minimap() const { return minimap_; }

Q_SIGNALS:
  void addNodeRequested(const QString& type, QPointF scenePos);
  void contextMenuRequested(QPoint globalPos, QPointF scenePos);
  void autoLayoutRequested();  // L
  void renameRequested();      // F2
  void bypassRequested();      // B

protected:
  void wheelEvent(QWheelEvent* e) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void keyPressEvent(QKeyEvent* e) override;
  bool focusNextPrevChild(bool) override { return false; }  // Tab opens the palette
  void contextMenuEvent(QContextMenuEvent* e) override;
  void resizeEvent(QResizeEvent* e) override;
  void scrollContentsBy(int dx, int dy) override;
  void drawBackground(QPainter* p, const QRectF& rect) override;

private:
  void fitRect(QRectF r);
  void updateDetail();  // level of detail follows the zoom
  bool detailed_ = true;
  GraphScene* scene_;
  NodePalette* palette_;
  Minimap* minimap_;
  QPointF paletteAt_;
  bool panning_ = false;
  QPoint panFrom_;
};

}  // namespace skg
