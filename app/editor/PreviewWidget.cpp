// The renderer (and its GL core prototypes) before any Qt GL header.
#include "preview/PreviewRenderer.h"

#include "PreviewWidget.h"

#include <algorithm>

#include <QMouseEvent>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QWheelEvent>

#include <glm/gtc/matrix_transform.hpp>

#include "CookScheduler.h"
#include "EditorModel.h"
#include "render/LafortuneViewNode.h"
#include "graph_runtime/values/ImageValue.h"
#include "graph_runtime/values/MeshValue.h"
#include "graph_runtime/values/NormalMapValue.h"
#include "graph_runtime/values/TangentFramesValue.h"

namespace skg {

PreviewWidget::PreviewWidget(EditorModel& model, CookScheduler& scheduler, QWidget* parent)
    : QOpenGLWidget(parent), model_(model), scheduler_(scheduler) {
  setObjectName("preview");
  setMinimumSize(320, 240);
  connect(&scheduler_, &CookScheduler::resultReady, this, &PreviewWidget::onResult);
  connect(&model_, &EditorModel::paramChanged, this, [this](const std::string& node, const std::string&) {
    if (node == view_) update();  // BRDF, light, camera: just draw again
  });
  auto structural = [this] {
    chooseViewNode();
    updateWanted();
    update();
  };
  connect(&model_, &EditorModel::graphReset, this, [this, structural] {
    viewChosen_ = false;
    structural();
  });
  connect(&model_, &EditorModel::nodeAdded, this, structural);
  connect(&model_, &EditorModel::nodeRemoved, this, structural);
  connect(&model_, &EditorModel::linkAdded, this, structural);
  connect(&model_, &EditorModel::linkRemoved, this, structural);
  structural();
}

PreviewWidget::~PreviewWidget() {
  makeCurrent();
  renderer_.reset();  // its GL objects belong to this widget's context
  doneCurrent();
}

void PreviewWidget::setViewNode(const std::string& id) {
  view_ = id;
  viewChosen_ = !id.empty();
  updateWanted();
  update();
}

void PreviewWidget::chooseViewNode() {
  const Graph& g = model_.graph();
  if (viewChosen_ && g.hasNode(view_)) return;
  viewChosen_ = false;
  view_.clear();
  for (const auto& [id, n] : g.nodes())
    if (n.type->name == "LafortuneView") {
      view_ = id;
      break;
    }
}

void PreviewWidget::updateWanted() {
  // The head first (a first picture within seconds), then the face map.
  std::vector<std::string> fast, slow;
  if (model_.graph().hasNode(view_))
    for (const Link& l : model_.graph().node(view_).inputs)
      (l.toPort == "normals" ? slow : fast).push_back(l.fromNode);
  scheduler_.setWanted("preview", 0, fast);
  scheduler_.setWanted("preview-normals", 1, slow);
}

ValuePtr PreviewWidget::inputValue(const std::string& port) const {
  if (!model_.graph().hasNode(view_)) return nullptr;
  for (const Link& l : model_.graph().node(view_).inputs) {
    if (l.toPort != port) continue;
    CachedResultPtr r = scheduler_.result(l.fromNode);
    if (!r) return nullptr;
    const auto& outs = model_.graph().node(l.fromNode).type->outputs;
    for (std::size_t i = 0; i < outs.size() && i < r->outputs.size(); ++i)
      if (outs[i].name == l.fromPort) return r->outputs[i];
  }
  return nullptr;
}

bool PreviewWidget::linked(const std::string& port) const {
  if (!model_.graph().hasNode(view_)) return false;
  for (const Link& l : model_.graph().node(view_).inputs)
    if (l.toPort == port) return true;
  return false;
}

void PreviewWidget::onResult(const std::string&) { update(); }

void PreviewWidget::initializeGL() {
  try {
    QOpenGLContext* ctx = context();
    renderer_ = std::make_unique<PreviewRenderer>(
        [ctx](const char* name) { return reinterpret_cast<void*>(ctx->getProcAddress(name)); });
  } catch (const std::exception& e) {
    glError_ = e.what();
  }
}

void PreviewWidget::paintGL() {
  if (!renderer_) return;
  const auto start = std::chrono::steady_clock::now();
  // Upload what changed; an input that went away (edited, unlinked) keeps
  // its last picture until the new one arrives, as in every live viewer.
  ValuePtr mesh = inputValue("mesh"), frames = inputValue("frames"), normals = inputValue("normals"),
           albedo = inputValue("albedo");
  try {
    if (mesh && frames && (mesh != mesh_ || frames != frames_)) {
      renderer_->setMesh(static_cast<const MeshValue&>(*mesh).mesh(), static_cast<const TangentFramesValue&>(*frames).frames());
      mesh_ = mesh;
      frames_ = frames;
      hasHead_ = true;
    }
    if (normals && normals != normals_) {
      renderer_->setNormalMap(static_cast<const NormalMapValue&>(*normals).normals());
      normals_ = normals;
      hasNormals_ = true;
    }
    if (albedo && albedo != albedo_) {
      renderer_->setAlbedo(static_cast<const ImageValue&>(*albedo).image());
      albedo_ = albedo;
    }
    // An input that is no longer linked at all goes back to the node's default (no head, flat, white).
    if (!linked("mesh") && mesh_) {
      renderer_->setMesh(MeshData{}, TangentFramesData{});
      mesh_.reset();
      frames_.reset();
      hasHead_ = false;
    }
    if (!linked("normals") && normals_) {
      renderer_->setNormalMap(cv::Mat(1, 1, CV_32FC3, cv::Scalar(0, 0, 1)));
      normals_.reset();
      hasNormals_ = false;
    }
    if (!linked("albedo") && albedo_) {
      renderer_->setAlbedo(cv::Mat(1, 1, CV_32FC3, cv::Scalar(1, 1, 1)));
      albedo_.reset();
    }
    PreviewSettings s;
    if (model_.graph().hasNode(view_)) s = previewSettingsFromParams(model_.graph().node(view_).params);
    s.width = int(width() * devicePixelRatioF());
    s.height = int(height() * devicePixelRatioF());
    s.output = PreviewOutput::Display;
    s.background = glm::vec3(0.05f, 0.05f, 0.06f);
    if (!hasHead_) s.lights.clear();
    renderer_->draw(s);
    // Finish, so the frame time shown is the frame's cost, not its submission's.
    context()->functions()->glFinish();
    glError_.clear();
  } catch (const std::exception& e) {
    glError_ = e.what();
  }
  frameMs_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  ++frameCount_;
  Q_EMIT frameDrawn();
  if (hasHead_ && !headAnnounced_) {
    headAnnounced_ = true;
    Q_EMIT headShown();
  }
}

int PreviewWidget::uploads() const { return renderer_ ? renderer_->uploads() : 0; }

QString PreviewWidget::statusText() const {
  if (!glError_.empty()) return "preview error: " + QString::fromStdString(glError_);
  if (view_.empty()) return "no LafortuneView node in the graph";
  QString s = QString("%1 · frame %2 ms").arg(QString::fromStdString(view_)).arg(frameMs_, 0, 'f', 1);
  // Why there is no head yet: nothing linked, something upstream failed, or still cooking.
  // The failure to name is the first one: a failed node none of whose inputs failed.
  std::string failed;
  if (const Graph& g = model_.graph(); g.hasNode(view_))
    for (const std::string& id : g.upstream({view_})) {
      const NodeStatus st = scheduler_.status(id);
      if (st.state != NodeState::Error) continue;
      const auto& ins = g.node(id).inputs;
      if (std::any_of(ins.begin(), ins.end(), [&](const Link& l) { return scheduler_.status(l.fromNode).state == NodeState::Error; }))
        continue;
      failed = id + ": " + st.message;
      break;
    }
  if (!hasHead_) {
    if (!linked("mesh") || !linked("frames")) s += " · no head: link a mesh and its frames (TangentBake) to this node";
    else if (!failed.empty()) s += " · no head: " + QString::fromStdString(failed);
    else s += " · cooking the head…";
  } else if (!hasNormals_ && !inputValue("normals")) {
    if (!linked("normals")) s += " · no normal map linked: the head is shown flat";
    else if (!failed.empty()) s += " · no face map: " + QString::fromStdString(failed);
    else s += " · cooking the face map…";
  }
  if (model_.graph().hasNode(view_))
    for (const Link& l : model_.graph().node(view_).inputs)
      if (scheduler_.isProxy(l.fromNode)) {
        s += " · quarter-resolution proxy, refining…";
        break;
      }
  return s;
}

void PreviewWidget::setParams(std::initializer_list<std::pair<const char*, ParamValue>> values, int mergeKey) {
  std::vector<std::pair<std::string, ParamValue>> list;
  for (const auto& [name, v] : values) list.emplace_back(name, v);
  model_.setParams(view_, list, mergeKey);
}

void PreviewWidget::mousePressEvent(QMouseEvent* e) {
  lastMouse_ = e->pos();
  dragButton_ = (e->button() == Qt::RightButton || e->modifiers() & Qt::ShiftModifier) ? Qt::RightButton : Qt::LeftButton;
}

void PreviewWidget::mouseMoveEvent(QMouseEvent* e) {
  if (dragButton_ == Qt::NoButton || !model_.graph().hasNode(view_)) return;
  const QPoint d = e->pos() - lastMouse_;
  lastMouse_ = e->pos();
  const ParamSet& p = model_.graph().node(view_).params;
  if (dragButton_ == Qt::LeftButton) {
    // Orbit: one degree per two pixels.
    setParams({{"azimuth_deg", std::clamp(p.getFloat("azimuth_deg") - d.x() * 0.5, -360.0, 360.0)},
               {"elevation_deg", std::clamp(p.getFloat("elevation_deg") + d.y() * 0.5, -89.0, 89.0)}},
              3);
  } else {
    // The light swings around the head's vertical axis and up and down, keeping its distance.
    glm::dvec3 l = p.getVec3("light1_position");
    const double r = glm::length(l);
    double az = std::atan2(l.x, l.z) + d.x() * 0.01;
    double el = std::asin(std::clamp(l.y / std::max(r, 1e-9), -1.0, 1.0)) - d.y() * 0.01;
    el = std::clamp(el, -1.5, 1.5);
    l = r * glm::dvec3(std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el));
    setParams({{"light1_position", l}}, 4);
  }
}

void PreviewWidget::mouseReleaseEvent(QMouseEvent*) {
  dragButton_ = Qt::NoButton;
  model_.endMerge();
}

void PreviewWidget::wheelEvent(QWheelEvent* e) {
  if (!model_.graph().hasNode(view_)) return;
  const double dist = model_.graph().node(view_).params.getFloat("distance");
  setParams({{"distance", std::clamp(dist * std::pow(0.999, e->angleDelta().y()), 0.01, 100.0)}}, 5);
}

}  // namespace skg
