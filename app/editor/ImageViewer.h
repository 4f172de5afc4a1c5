#pragma once
// The 2D viewer: the selected node's picture outputs with zoom (wheel, about
// the cursor) and pan (drag), a channel choice, normal maps encoded or as
// shaded relief, and the value under the cursor. For RegionMask the labels
// are shown over the albedo, with the region points drawn on it: drag them to
// move them (one undoable step per drag). Tangent frames are drawn over the
// mesh's UV layout (framesPicture). "A/B" wipes between the shown output (A,
// left) and any other picture output of the graph (B, right, at A's size):
// drag the line to move it; the readout reads the side under the cursor.

#include <QImage>
#include <QWidget>

#include "Histogram.h"

#include "graph_runtime/Value.h"
#include "ValueDisplay.h"

class QComboBox;
class QLabel;

class QCheckBox;

namespace skg {

class CookScheduler;
class EditorModel;
struct CachedResult;

class ImageCanvas : public QWidget {
  Q_OBJECT
public:
  explicit ImageCanvas(QWidget* parent);
  void setImage(const QImage& image, bool keepView);
  const QImage& image() const { return image_; }
  void setPoints(std::vector<std::pair<QString, QPointF>> uvPoints);  // empty: no overlay
  // The B picture of an A/B wipe, at the image's size (null: no wipe); the wipe at a fraction of the width.
  void setCompare(const QImage& b);
  bool comparing() const { return !compare_.isNull(); }
  void setWipe(double fraction);
  double wipe() const { return wipe_; }
  void setPlaceholder(const QString& text) {  // shown while there is no picture
    placeholder_ = text;
    update();
  }
  void fit();
  double zoom() const { return zoom_; }
  QPointF imageToWidget(QPointF imagePx) const;
  QPointF widgetToImage(QPointF widgetPx) const;
  QPointF uvToWidget(QPointF uv) const;

Q_SIGNALS:
  void pointDragged(int index, QPointF uv, bool finished);
  void hovered(QPoint imagePixel);

protected:
  void paintEvent(QPaintEvent*) override;
  void wheelEvent(QWheelEvent* e) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void resizeEvent(QResizeEvent*) override;

private:
  QImage image_, compare_;
  double wipe_ = 0.5;
  bool draggingWipe_ = false;
  std::vector<std::pair<QString, QPointF>> points_;
  QString placeholder_ = "no picture yet";
  double zoom_ = 1.0;
  QPointF offset_;  // widget position of the image's top-left corner
  QPoint lastMouse_;
  int dragPoint_ = -1;
  bool panning_ = false, fitted_ = false;
};

class ImageViewer : public QWidget {
  Q_OBJECT
public:
  ImageViewer(EditorModel& model, CookScheduler& scheduler, QWidget* parent = nullptr);
  void showNode(const std::string& id);
  ImageCanvas* canvas() const { return canvas_; }
  HistogramWidget* histogram() const { return histogram_; }
  QCheckBox* tileToggle() const { return tile_; }
  // B of the A/B wipe: a node's output by index (empty node: no wipe).
  void setCompare(const std::string& node, int port);
  // The info line for the mouse over a pixel of the picture: the output's
  // description, the value there as stored (describePixel), and the zoom.
  QString readoutAt(QPoint picturePixel) const;

private:
  void refresh(bool keepView);
  void onResult(const std::string& node);
  std::string albedoSource() const;  // RegionMask's albedo input node, if linked
  void fillCompareChoices();
  void updateWanted();
  QImage pictureOf(const Value& v, const CachedResult& result, const DisplayOptions& o) const;
  std::string compareNode_;
  int comparePort_ = -1;
  QComboBox* compare_ = nullptr;
  EditorModel& model_;
  CookScheduler& scheduler_;
  std::string node_;
  QComboBox *port_, *channel_, *normals_;
  QCheckBox* tile_;  // the picture 2x2, to judge how a grown map tiles
  bool tiled_ = false;  // the canvas shows the picture 2x2 now
  QLabel* info_;
  ImageCanvas* canvas_;
  HistogramWidget* histogram_;
};

}  // namespace skg
