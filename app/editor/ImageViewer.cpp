#include "ImageViewer.h"

#include <QCheckBox>
#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QMouseEvent>
#include <QPainter>
#include <QPushButton>
#include <QVBoxLayout>

#include "CookScheduler.h"
#include "EditorModel.h"
#include "ValueDisplay.h"
#include "graph_runtime/values/ImageValue.h"
#include "graph_runtime/values/LabelMapValue.h"
#include "graph_runtime/values/MeshValue.h"
#include "graph_runtime/values/NormalMapValue.h"
#include "graph_runtime/values/PhotoSetValue.h"
#include "graph_runtime/values/TangentFramesValue.h"

namespace skg {

// --- Canvas -------------------------------------------------------------------

ImageCanvas::ImageCanvas(QWidget* parent) : QWidget(parent) {
  setObjectName("imageCanvas");
  setMouseTracking(true);
  setMinimumSize(200, 150);
}

void ImageCanvas::setImage(const QImage& image, bool keepView) {
  const bool sameSize = image.size() == image_.size();
  image_ = image;
  if (!keepView || !sameSize || !fitted_) fit();
  update();
}

void ImageCanvas::setPoints(std::vector<std::pair<QString, QPointF>> uvPoints) {
  points_ = std::move(uvPoints);
  update();
}

void ImageCanvas::setCompare(const QImage& b) {
  compare_ = b;
  update();
}

void ImageCanvas::setWipe(double fraction) {
  wipe_ = std::clamp(fraction, 0.0, 1.0);
  update();
}

void ImageCanvas::fit() {
  if (image_.isNull()) return;
  zoom_ = std::min(width() / double(image_.width()), height() / double(image_.height()));
  offset_ = QPointF((width() - image_.width() * zoom_) / 2, (height() - image_.height() * zoom_) / 2);
  fitted_ = true;
  update();
}

QPointF ImageCanvas::imageToWidget(QPointF p) const { return offset_ + p * zoom_; }
QPointF ImageCanvas::widgetToImage(QPointF p) const { return (p - offset_) / zoom_; }
// UV: u right, v up; row 0 of the image is v = 1.
QPointF ImageCanvas::uvToWidget(QPointF uv) const {
  return imageToWidget(QPointF(uv.x() * image_.width(), (1.0 - uv.y()) * image_.height()));
}

void ImageCanvas::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(28, 28, 30));
  if (image_.isNull()) {
    p.setPen(QColor(160, 160, 160));
    p.drawText(rect().adjusted(12, 12, -12, -12), Qt::AlignCenter | Qt::TextWordWrap, placeholder_);
    return;
  }
  // Magnified texels stay crisp; minified ones are filtered.
  p.setRenderHint(QPainter::SmoothPixmapTransform, zoom_ < 1.0);
  const QRectF shown(offset_, QSizeF(image_.width() * zoom_, image_.height() * zoom_));
  p.drawImage(shown, image_);
  if (!compare_.isNull()) {
    // B right of the wipe, A left of it, each labelled.
    const double x = shown.left() + wipe_ * shown.width();
    p.save();
    p.setClipRect(QRectF(QPointF(x, shown.top()), shown.bottomRight()));
    p.drawImage(shown, compare_);
    p.restore();
    p.setPen(QPen(Qt::white, 1.5));
    p.drawLine(QPointF(x, shown.top()), QPointF(x, shown.bottom()));
    p.drawText(QPointF(x - 16, shown.top() + 14), "A");
    p.drawText(QPointF(x + 6, shown.top() + 14), "B");
  }
  p.setRenderHint(QPainter::Antialiasing);
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const QPointF w = uvToWidget(points_[i].second);
    p.setPen(QPen(Qt::black, 3));
    p.setBrush(int(i) == dragPoint_ ? QColor(255, 200, 60) : Qt::white);
    p.drawEllipse(w, 6, 6);
    p.setPen(Qt::white);
    p.drawText(w + QPointF(9, -6), points_[i].first);
  }
}

void ImageCanvas::wheelEvent(QWheelEvent* e) {
  const double f = std::pow(1.0015, e->angleDelta().y());
  const QPointF at = e->position();
  const QPointF img = widgetToImage(at);
  zoom_ = std::clamp(zoom_ * f, 0.01, 64.0);
  offset_ = at - img * zoom_;
  update();
}

void ImageCanvas::mousePressEvent(QMouseEvent* e) {
  lastMouse_ = e->pos();
  if (!compare_.isNull() && std::abs(e->position().x() - imageToWidget(QPointF(wipe_ * image_.width(), 0)).x()) < 6) {
    draggingWipe_ = true;
    return;
  }
  for (std::size_t i = 0; i < points_.size(); ++i)
    if (QLineF(uvToWidget(points_[i].second), e->position()).length() < 9) {
      dragPoint_ = int(i);
      update();
      return;
    }
  panning_ = true;
}

void ImageCanvas::mouseMoveEvent(QMouseEvent* e) {
  if (draggingWipe_) {
    setWipe(widgetToImage(e->position()).x() / std::max(1, image_.width()));
  } else if (dragPoint_ >= 0) {
    const QPointF img = widgetToImage(e->position());
    QPointF uv(img.x() / image_.width(), 1.0 - img.y() / image_.height());
    uv = QPointF(std::clamp(uv.x(), 0.0, 1.0), std::clamp(uv.y(), 0.0, 1.0));
    points_[std::size_t(dragPoint_)].second = uv;
    update();
    Q_EMIT pointDragged(dragPoint_, uv, false);
  } else if (panning_) {
    offset_ += e->pos() - lastMouse_;
    update();
  }
  lastMouse_ = e->pos();
  const QPointF img = widgetToImage(e->position());
  Q_EMIT hovered(QPoint(int(std::floor(img.x())), int(std::floor(img.y()))));
}

void ImageCanvas::mouseReleaseEvent(QMouseEvent*) {
  if (dragPoint_ >= 0) Q_EMIT pointDragged(dragPoint_, points_[std::size_t(dragPoint_)].second, true);
  dragPoint_ = -1;
  panning_ = false;
  draggingWipe_ = false;
  update();
}

void ImageCanvas::resizeEvent(QResizeEvent*) {
  if (fitted_) fit();
}

// --- Viewer -------------------------------------------------------------------

ImageViewer::ImageViewer(EditorModel& model, CookScheduler& scheduler, QWidget* parent)
    : QWidget(parent), model_(model), scheduler_(scheduler), port_(new QComboBox(this)), channel_(new QComboBox(this)),
      normals_(new QComboBox(this)), tile_(new QCheckBox("2×2", this)), info_(new QLabel(this)), canvas_(new ImageCanvas(this)),
      histogram_(new HistogramWidget(this)) {
  setObjectName("imageViewer");
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  auto* bar = new QHBoxLayout;
  channel_->addItems({"RGB", "R", "G", "B", "A"});
  normals_->addItems({"encoded", "relief"});
  normals_->setToolTip("Normal maps: encoded as colours (n * 0.5 + 0.5) or as shaded relief");
  auto* fit = new QPushButton("Fit", this);
  bar->addWidget(port_);
  bar->addWidget(channel_);
  bar->addWidget(normals_);
  bar->addWidget(fit);
  tile_->setObjectName("tile");
  tile_->setToolTip("Show the picture 2×2, to judge how a grown map tiles");
  bar->addWidget(tile_);
  compare_ = new QComboBox(this);
  compare_->setObjectName("compare");
  compare_->setToolTip("A/B: wipe between this output (A, left) and another (B, right); drag the line");
  // On a row of its own, so long "B: node.port" entries do not widen the dock (and narrow the graph view).
  compare_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  compare_->setMinimumContentsLength(12);
  compare_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
  bar->addStretch();
  layout->addLayout(bar);
  auto* compareRow = new QHBoxLayout;
  compareRow->addWidget(new QLabel("A/B:", this));
  compareRow->addWidget(compare_, 1);
  layout->addLayout(compareRow);
  layout->addWidget(canvas_, 1);
  layout->addWidget(histogram_);
  info_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(info_);
  connect(fit, &QPushButton::clicked, canvas_, &ImageCanvas::fit);
  connect(port_, &QComboBox::currentIndexChanged, this, [this] { refresh(false); });
  connect(channel_, &QComboBox::currentIndexChanged, this, [this] { refresh(true); });
  connect(normals_, &QComboBox::currentIndexChanged, this, [this] { refresh(true); });
  connect(tile_, &QCheckBox::toggled, this, [this] { refresh(false); });
  connect(compare_, &QComboBox::activated, this, [this](int i) {
    const QStringList target = compare_->itemData(i).toStringList();
    if (target.size() == 2) setCompare(target[0].toStdString(), target[1].toInt());
    else setCompare({}, -1);
  });
  for (auto signal : {&EditorModel::nodeAdded, &EditorModel::nodeRemoved})
    connect(&model_, signal, this, [this](const std::string&) { fillCompareChoices(); });
  connect(&model_, &EditorModel::graphReset, this, [this] {
    setCompare({}, -1);
    fillCompareChoices();
  });
  connect(&scheduler_, &CookScheduler::resultReady, this, &ImageViewer::onResult);
  connect(&scheduler_, &CookScheduler::statusChanged, this, [this](const std::string& node) {
    if (node == node_ && !scheduler_.result(node_)) refresh(true);  // "cooking…" becomes the error, or progress
  });
  connect(&model_, &EditorModel::paramChanged, this, [this](const std::string& n, const std::string& p) {
    if (n == node_ && p == "points") refresh(true);
  });
  connect(&model_, &EditorModel::nodeRemoved, this, [this](const std::string& id) {
    if (id == node_) showNode({});
    if (id == compareNode_) setCompare({}, -1);
  });
  connect(canvas_, &ImageCanvas::pointDragged, this, [this](int index, QPointF uv, bool finished) {
    if (!model_.graph().hasNode(node_)) return;
    auto pts = model_.graph().node(node_).params.getPoints("points");
    if (index < 0 || index >= int(pts.size())) return;
    pts[std::size_t(index)].position = {uv.x(), uv.y()};
    model_.setParam(node_, "points", ParamValue(pts), 2);
    if (finished) model_.endMerge();
  });
  connect(canvas_, &ImageCanvas::hovered, this, [this](QPoint px) { info_->setText(readoutAt(px)); });
}

QString ImageViewer::readoutAt(QPoint px) const {
  const QImage& img = canvas_->image();
  QString text = port_->itemData(port_->currentIndex(), Qt::UserRole + 1).toString();
  QSize one = img.size();  // one copy of the picture
  if (tiled_ && img.valid(px)) {
    one = QSize(img.width() / 2, img.height() / 2);
    px = QPoint(px.x() % one.width(), px.y() % one.height());
  }
  if (img.valid(px)) {
    // The stored value where the picture can say it; the display bytes otherwise (a RegionMask's overlay).
    // Right of an A/B wipe, B's value (at the same place of B's own pixels).
    QString value;
    const bool onB = canvas_->comparing() && px.x() >= canvas_->wipe() * img.width();
    const CachedResultPtr r = scheduler_.result(onB ? compareNode_ : node_);
    const int port = onB ? comparePort_ : std::max(0, port_->currentIndex());
    if (onB) text = "B " + QString::fromStdString(compareNode_) + ":";
    if (r && std::size_t(port) < r->outputs.size())
      value = describePixel(*r->outputs[std::size_t(port)], QPointF((px.x() + 0.5) / one.width(), (px.y() + 0.5) / one.height()));
    if (value.isEmpty()) {
      const QColor c = img.pixelColor(px);
      value = QString("(%1, %2)  display %3 %4 %5").arg(px.x()).arg(px.y()).arg(c.red()).arg(c.green()).arg(c.blue());
    }
    text += "   " + value;
  }
  text += QString("   zoom %1 %").arg(int(canvas_->zoom() * 100));
  return text;
}

std::string ImageViewer::albedoSource() const {
  if (!model_.graph().hasNode(node_)) return {};
  for (const Link& l : model_.graph().node(node_).inputs)
    if (l.toPort == "albedo") return l.fromNode;
  return {};
}

void ImageViewer::fillCompareChoices() {
  QSignalBlocker b(compare_);
  compare_->clear();
  compare_->addItem("off");
  for (const auto& [id, n] : model_.graph().nodes())
    for (std::size_t i = 0; i < n.type->outputs.size(); ++i) {
      const ValueType t = n.type->outputs[i].type;
      if (t != ValueType::Image && t != ValueType::NormalMap && t != ValueType::LabelMap && t != ValueType::PhotoSet) continue;
      compare_->addItem(QString("B: %1.%2").arg(QString::fromStdString(id), QString::fromStdString(n.type->outputs[i].name)),
                        QStringList{QString::fromStdString(id), QString::number(i)});
      if (id == compareNode_ && int(i) == comparePort_) compare_->setCurrentIndex(compare_->count() - 1);
    }
}

void ImageViewer::setCompare(const std::string& node, int port) {
  const bool valid = model_.graph().hasNode(node) && port >= 0 && std::size_t(port) < model_.graph().node(node).type->outputs.size();
  compareNode_ = valid ? node : std::string();
  comparePort_ = valid ? port : -1;
  fillCompareChoices();
  updateWanted();
  refresh(true);
}

void ImageViewer::updateWanted() {
  std::vector<std::string> wanted;
  if (!node_.empty()) wanted.push_back(node_);
  if (const std::string a = albedoSource(); !a.empty() && model_.graph().node(node_).type->name == "RegionMask")
    wanted.push_back(a);
  if (!compareNode_.empty()) wanted.push_back(compareNode_);
  scheduler_.setWanted("viewer", 1, wanted);
}

// A value's picture; tangent frames are drawn over their node's mesh output.
QImage ImageViewer::pictureOf(const Value& v, const CachedResult& result, const DisplayOptions& o) const {
  if (v.type() == ValueType::TangentFrames)
    for (const ValuePtr& out : result.outputs)
      if (out && out->type() == ValueType::Mesh)
        return framesPicture(static_cast<const MeshValue&>(*out).mesh(), static_cast<const TangentFramesValue&>(v).frames(), 1024);
  return displayImage(v, o);
}

void ImageViewer::showNode(const std::string& id) {
  node_ = model_.graph().hasNode(id) ? id : std::string();
  {
    QSignalBlocker b(port_);
    port_->clear();
    if (!node_.empty()) {
      const auto& outs = model_.graph().node(node_).type->outputs;
      for (std::size_t i = 0; i < outs.size(); ++i) port_->addItem(QString::fromStdString(outs[i].name), int(i));
    }
  }
  updateWanted();
  refresh(false);
}

void ImageViewer::onResult(const std::string& node) {
  if (node == node_ || node == albedoSource() || node == compareNode_) refresh(true);
}

void ImageViewer::refresh(bool keepView) {
  if (node_.empty()) {
    canvas_->setImage({}, false);
    canvas_->setPoints({});
    info_->setText("Select a node to view its output.");
    return;
  }
  const GraphNode& n = model_.graph().node(node_);
  CachedResultPtr r = scheduler_.result(node_);
  const int port = std::max(0, port_->currentIndex());
  DisplayOptions o;
  o.channel = DisplayChannel(channel_->currentIndex());
  o.normals = NormalDisplay(normals_->currentIndex());
  QImage image;
  QString text;
  if (r && std::size_t(port) < r->outputs.size()) {
    const Value& v = *r->outputs[std::size_t(port)];
    image = pictureOf(v, *r, o);
    text = describeValue(v);
    if (scheduler_.isProxy(node_)) text += "  (quarter-resolution proxy, refining…)";
    // RegionMask: the labels over the albedo they were made from, and its points.
    if (n.type->name == "RegionMask" && v.type() == ValueType::LabelMap) {
      if (CachedResultPtr a = scheduler_.result(albedoSource()); a && !a->outputs.empty()) {
        for (const auto& out : a->outputs)
          if (out->type() == ValueType::Image) {
            QImage albedo = displayImage(*out, {}).scaled(image.size(), Qt::IgnoreAspectRatio, Qt::SmoothTransformation);
            QPainter p(&albedo);
            p.setOpacity(0.45);
            p.drawImage(0, 0, image);
            p.end();
            image = albedo;
            break;
          }
      }
    }
  } else {
    const NodeStatus s = scheduler_.status(node_);
    text = s.state == NodeState::Error       ? "error: " + QString::fromStdString(s.message)
           : s.state == NodeState::Computing ? QString("cooking… %1 %").arg(int(s.progress * 100))
                                             : QString("cooking…");
    canvas_->setPlaceholder(s.state == NodeState::Error ? text : QString("no picture yet"));
  }
  std::vector<std::pair<QString, QPointF>> points;
  if (n.type->name == "RegionMask")
    for (const NamedPoint& pt : n.params.getPoints("points"))
      points.emplace_back(QString::fromStdString(pt.name), QPointF(pt.position.x, pt.position.y));
  // The histogram of the values as stored.
  ChannelHistogram hist;
  if (r && std::size_t(port) < r->outputs.size()) {
    const Value& v = *r->outputs[std::size_t(port)];
    if (v.type() == ValueType::NormalMap) hist = histogramOf(static_cast<const NormalMapValue&>(v).normals(), 64, true);
    else if (v.type() == ValueType::Image) hist = histogramOf(static_cast<const ImageValue&>(v).image(), 64, false);
    else if (v.type() == ValueType::PhotoSet && !static_cast<const PhotoSetValue&>(v).images().empty())
      hist = histogramOf(static_cast<const PhotoSetValue&>(v).images().front(), 64, false);
  }
  histogram_->setHistogram(std::move(hist));
  // 2x2, for judging seams of anything grown (not with RegionMask's points on top).
  tiled_ = tile_->isChecked() && points.empty() && !image.isNull();
  if (tiled_) {
    QImage four(image.width() * 2, image.height() * 2, image.format());
    QPainter p(&four);
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) p.drawImage(i * image.width(), j * image.height(), image);
    p.end();
    image = four;
  }
  // B of the wipe at A's size, tiled as A is.
  QImage b;
  if (CachedResultPtr rb = scheduler_.result(compareNode_); rb && !image.isNull() && std::size_t(comparePort_) < rb->outputs.size()) {
    const QImage one = pictureOf(*rb->outputs[std::size_t(comparePort_)], *rb, o);
    if (!one.isNull()) {
      const QSize size = tiled_ ? image.size() / 2 : image.size();
      const QImage scaled = one.scaled(size, Qt::IgnoreAspectRatio, Qt::SmoothTransformation);
      b = QImage(image.size(), image.format());
      QPainter p(&b);
      for (int j = 0; j < (tiled_ ? 2 : 1); ++j)
        for (int i = 0; i < (tiled_ ? 2 : 1); ++i) p.drawImage(i * size.width(), j * size.height(), scaled);
    }
  }
  // While a node recooks after an edit its last picture stays up (a point drag keeps its canvas).
  if (!image.isNull() || !keepView) canvas_->setImage(image, keepView);
  if (!image.isNull() || compareNode_.empty()) canvas_->setCompare(b);
  canvas_->setPoints(points);
  port_->setItemData(port, text, Qt::UserRole + 1);
  info_->setText(text);
}

}  // namespace skg
