// The renderer (and its GL core prototypes) before any Qt GL header.
#include "preview/PreviewRenderer.h"

#include "PreviewWidget.h"

#include <algorithm>

#include <QMouseEvent>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QWheelEvent>

#include <opencv2/imgproc.hpp>

#include "CookScheduler.h"
#include "EditorModel.h"
#include "PreviewSources.h"
#include "ThreadMailbox.h"
#include "mesh/DefaultHead.h"
#include "render/LafortuneViewNode.h"
#include "graph_runtime/values/ImageValue.h"
#include "graph_runtime/values/MeshValue.h"
#include "graph_runtime/values/NormalMapValue.h"
#include "graph_runtime/values/TangentFramesValue.h"

namespace skg {
namespace {

// The output a map preview shows: the first NormalMap, else the first Image; -1 for none.
int mapOutput(const NodeTypeInfo& type) {
  if (type.name == "LafortuneView") return -1;
  for (ValueType wanted : {ValueType::NormalMap, ValueType::Image})
    for (std::size_t i = 0; i < type.outputs.size(); ++i)
      if (type.outputs[i].type == wanted) return int(i);
  return -1;
}

// Any float image as the renderer's albedo: grey replicated, extra channels dropped.
cv::Mat asAlbedo(const cv::Mat& image) {
  cv::Mat f = image;
  if (f.depth() != CV_32F) image.convertTo(f, CV_32F);
  if (f.channels() >= 3) return f;
  std::vector<cv::Mat> ch;
  cv::split(f, ch);
  cv::Mat rgb;
  cv::merge(std::vector<cv::Mat>{ch[0], ch[0], ch[0]}, rgb);
  return rgb;
}

constexpr double kTurntableDegPerSecond = 30.0;
constexpr int kFaceMapWidth = 4096, kFaceMapHeight = 2048;  // the scale a smaller map is tiled at

}  // namespace

PreviewWidget::PreviewWidget(EditorModel& model, CookScheduler& scheduler, QWidget* parent)
    : QOpenGLWidget(parent), model_(model), scheduler_(scheduler) {
  setObjectName("preview");
  setMinimumSize(320, 240);
  for (const ParamSpec& p : model_.graph().registry().get("LafortuneView").params) viewerParams_.set(p.name, p.defaultValue);
  // The default head is a bust: look at its head, as the default graph's view does.
  viewerParams_.set("target_height", ParamValue(kDefaultHeadTargetHeight));
  connect(&scheduler_, &CookScheduler::resultReady, this, [this](const std::string&) { update(); });
  connect(&model_, &EditorModel::paramChanged, this, [this](const std::string& node, const std::string&) {
    if (node == view_) update();  // BRDF, light, camera: just draw again
  });
  auto structural = [this] {
    chooseViewNode();
    if (!mapNode_.empty() && !model_.graph().hasNode(mapNode_)) mapNode_.clear();
    updateWanted();
    update();
  };
  connect(&model_, &EditorModel::graphReset, this, [this, structural] {
    viewChosen_ = false;
    mapNode_.clear();
    structural();
  });
  connect(&model_, &EditorModel::nodeAdded, this, structural);
  connect(&model_, &EditorModel::nodeRemoved, this, structural);
  connect(&model_, &EditorModel::linkAdded, this, structural);
  connect(&model_, &EditorModel::linkRemoved, this, structural);
  turntable_.setInterval(16);
  connect(&turntable_, &QTimer::timeout, this, [this] {
    const auto now = std::chrono::steady_clock::now();
    turntableDeg_ = std::fmod(turntableDeg_ + kTurntableDegPerSecond * std::chrono::duration<double>(now - turntableLast_).count(), 360.0);
    turntableLast_ = now;
    update();
  });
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

void PreviewWidget::showSelection(const std::string& node) {
  if (!followSelection_) return;
  const Graph& g = model_.graph();
  std::string map;
  if (g.hasNode(node)) {
    if (g.node(node).type->name == "LafortuneView") {
      setViewNode(node);
    } else if (mapOutput(*g.node(node).type) >= 0) {
      map = node;
    }
  }
  if (map == mapNode_) return;
  mapNode_ = map;
  updateWanted();
  update();
}

void PreviewWidget::setFollowSelection(bool on) { followSelection_ = on; }

void PreviewWidget::setTileAtFaceScale(bool on) {
  tileAtFaceScale_ = on;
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
  // The head first (a first picture within seconds), then the face map or the selected map.
  std::vector<std::string> fast, slow;
  const bool mapReplacesNormals = !mapNode_.empty();
  if (model_.graph().hasNode(view_))
    for (const Link& l : model_.graph().node(view_).inputs) {
      if (l.toPort == "normals" && mapReplacesNormals) continue;
      (l.toPort == "normals" ? slow : fast).push_back(l.fromNode);
    }
  if (!mapNode_.empty()) slow.push_back(mapNode_);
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

ValuePtr PreviewWidget::mapValue() const {
  if (!model_.graph().hasNode(mapNode_)) return nullptr;
  const int out = mapOutput(*model_.graph().node(mapNode_).type);
  CachedResultPtr r = scheduler_.result(mapNode_);
  if (!r || out < 0 || std::size_t(out) >= r->outputs.size()) return nullptr;
  return r->outputs[std::size_t(out)];
}

bool PreviewWidget::linked(const std::string& port) const {
  if (!model_.graph().hasNode(view_)) return false;
  for (const Link& l : model_.graph().node(view_).inputs)
    if (l.toPort == port) return true;
  return false;
}

const ParamSet& PreviewWidget::viewParams() const {
  return model_.graph().hasNode(view_) ? model_.graph().node(view_).params : viewerParams_;
}

void PreviewWidget::initializeGL() {
  try {
    QOpenGLContext* ctx = context();
    renderer_ = std::make_unique<PreviewRenderer>(
        [ctx](const char* name) { return reinterpret_cast<void*>(ctx->getProcAddress(name)); });
  } catch (const std::exception& e) {
    glError_ = e.what();
  }
}

void PreviewWidget::requestDefaultHead() {
  if (defaultHeadRequested_) return;
  defaultHeadRequested_ = true;
  std::weak_ptr<int> alive = alive_;
  ThreadMailbox* mailbox = applicationMailbox();  // made on the UI thread
  runOnThreadPool([this, alive, mailbox] {
    std::shared_ptr<const PreviewHead> head = defaultPreviewHead();
    mailbox->post([this, alive, head] {
      if (alive.expired()) return;
      defaultHead_ = head;
      update();
    });
  });
}

// The head: the LafortuneView's mesh and frames when linked; the default
// head when nothing in the graph supplies one and a map is to be shown (or
// there is no LafortuneView at all); else none, with the reason in the status.
void PreviewWidget::syncHead() {
  if (graphHasHead()) {
    ValuePtr mesh = inputValue("mesh"), frames = inputValue("frames");
    // An input that went away (edited) keeps its last picture until the new one arrives.
    if (mesh && frames && (mesh != mesh_ || frames != frames_)) {
      renderer_->setMesh(static_cast<const MeshValue&>(*mesh).mesh(), static_cast<const TangentFramesValue&>(*frames).frames());
      mesh_ = mesh;
      frames_ = frames;
      hasHead_ = true;
      headIsDefault_ = false;
    }
    return;
  }
  if (view_.empty() || !mapNode_.empty()) {
    requestDefaultHead();
    if (defaultHead_ && !headIsDefault_) {
      renderer_->setMesh(defaultHead_->mesh, defaultHead_->frames);
      mesh_.reset();
      frames_.reset();
      hasHead_ = headIsDefault_ = true;
    }
    return;
  }
  if (hasHead_) {
    renderer_->setMesh(MeshData{}, TangentFramesData{});
    mesh_.reset();
    frames_.reset();
    hasHead_ = headIsDefault_ = false;
  }
}

// The maps: the selected map where there is one, else the LafortuneView's
// inputs, else flat normals and the head's own albedo (white on a graph's
// head without one). A map still cooking keeps the last picture.
void PreviewWidget::syncMaps() {
  const ValueType mapType = model_.graph().hasNode(mapNode_)
                                ? model_.graph().node(mapNode_).type->outputs[std::size_t(mapOutput(*model_.graph().node(mapNode_).type))].type
                                : ValueType::Mesh;
  ValuePtr normals, albedo;
  bool flat = false;
  if (mapType == ValueType::NormalMap) normals = mapValue();
  else if (mapType == ValueType::Image || !linked("normals")) flat = true;
  else normals = inputValue("normals");
  if (normals && normals != normals_) {
    renderer_->setNormalMap(static_cast<const NormalMapValue&>(*normals).normals());
    normals_ = normals;
    hasNormals_ = true;
  } else if (flat && hasNormals_) {
    renderer_->setNormalMap(cv::Mat(1, 1, CV_32FC3, cv::Scalar(0, 0, 1)));
    normals_.reset();
    hasNormals_ = false;
  }
  enum class Albedo { Value, HeadDefault, White } want = Albedo::White;
  if (mapType == ValueType::Image) albedo = mapValue(), want = Albedo::Value;
  else if (headIsDefault_) want = Albedo::HeadDefault;
  else if (linked("albedo")) albedo = inputValue("albedo"), want = Albedo::Value;
  if (albedo && albedo != albedo_) {
    renderer_->setAlbedo(asAlbedo(static_cast<const ImageValue&>(*albedo).image()));
    albedo_ = albedo;
    defaultAlbedoShown_ = false;
  } else if (want == Albedo::HeadDefault && defaultHead_ && (!defaultAlbedoShown_ || albedo_)) {
    renderer_->setAlbedo(defaultHead_->albedo);
    albedo_.reset();
    defaultAlbedoShown_ = true;
  } else if (want == Albedo::White && (albedo_ || defaultAlbedoShown_)) {
    renderer_->setAlbedo(cv::Mat(1, 1, CV_32FC3, cv::Scalar(1, 1, 1)));
    albedo_.reset();
    defaultAlbedoShown_ = false;
  }
}

void PreviewWidget::applyViewerSettings(PreviewSettings& s) {
  s.camera.azimuthDeg += float(turntableDeg_);
  // A selected map smaller than a face map, at the face map's texel scale.
  if (!mapNode_.empty() && tileAtFaceScale_) {
    const Value* shown = normals_ ? static_cast<const Value*>(normals_.get()) : albedo_.get();
    cv::Size size;
    if (const auto* n = dynamic_cast<const NormalMapValue*>(shown)) size = n->normals().size();
    if (const auto* a = dynamic_cast<const ImageValue*>(shown)) size = a->image().size();
    if (size.width > 0 && scheduler_.isProxy(mapNode_)) size = cv::Size(int(size.width / CookScheduler::kProxyScale), int(size.height / CookScheduler::kProxyScale));
    if (size.width > 0) {
      const glm::vec2 repeat(std::max(1.0f, float(kFaceMapWidth) / float(size.width)), std::max(1.0f, float(kFaceMapHeight) / float(size.height)));
      (normals_ ? s.normalMapRepeat : s.albedoRepeat) = repeat;
    }
  }
  const bool environment = lighting_ == LightingPreset::Studio || lighting_ == LightingPreset::Overcast || lighting_ == LightingPreset::File;
  if (environment && lightingReady()) {
    s.lights.clear();
    s.environment.enabled = true;
    s.environment.background = background_ == Background::Environment;
    s.environment.backgroundLevel = 1.5f;
  } else if (lighting_ == LightingPreset::Flash) {
    s.lights = {PreviewLight{renderer_->cameraPosition(s), false, glm::vec3(1.0f), 1.0f}};
  }
  s.background = background_ == Background::Grey ? glm::vec3(0.36f) : glm::vec3(0.05f, 0.05f, 0.06f);
}

void PreviewWidget::paintGL() {
  if (!renderer_) return;
  const auto start = std::chrono::steady_clock::now();
  try {
    syncHead();
    syncMaps();
    if (lightingReady() && environments_.count(lighting_) && uploadedEnvironment_ != lighting_) {
      renderer_->setEnvironment(*environments_.at(lighting_));
      uploadedEnvironment_ = lighting_;
    }
    PreviewSettings s = previewSettingsFromParams(viewParams());
    s.width = int(width() * devicePixelRatioF());
    s.height = int(height() * devicePixelRatioF());
    s.output = PreviewOutput::Display;
    applyViewerSettings(s);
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

// --- Lighting ------------------------------------------------------------------

bool PreviewWidget::lightingReady() const {
  if (lighting_ == LightingPreset::Graph || lighting_ == LightingPreset::Flash) return true;
  return environments_.count(lighting_) != 0;
}

void PreviewWidget::setLighting(LightingPreset preset) {
  if (preset == LightingPreset::File && !environments_.count(LightingPreset::File)) return;  // setEnvironmentFile chooses one
  lighting_ = preset;
  environmentError_.clear();
  requestEnvironment();
  update();
}

void PreviewWidget::setEnvironmentFile(const std::filesystem::path& file) {
  environmentError_.clear();
  environmentPending_ = true;
  std::weak_ptr<int> alive = alive_;
  ThreadMailbox* mailbox = applicationMailbox();
  runOnThreadPool([this, alive, mailbox, file] {
    std::shared_ptr<const PrefilteredEnvironment> env;
    std::string error;
    try {
      env = buildPresetEnvironment(LightingPreset::File, file);
    } catch (const std::exception& e) {
      error = e.what();
    }
    mailbox->post([this, alive, env, error, file] {
      if (alive.expired()) return;
      environmentPending_ = false;
      if (!env) {
        environmentError_ = error;
      } else {
        environments_[LightingPreset::File] = env;
        if (uploadedEnvironment_ == LightingPreset::File) uploadedEnvironment_ = LightingPreset::Graph;  // a new file: upload again
        lighting_ = LightingPreset::File;
      }
      update();
    });
  });
}

void PreviewWidget::requestEnvironment() {
  if (lighting_ != LightingPreset::Studio && lighting_ != LightingPreset::Overcast) return;
  if (environments_.count(lighting_)) return;
  const LightingPreset preset = lighting_;
  environmentPending_ = true;
  std::weak_ptr<int> alive = alive_;
  ThreadMailbox* mailbox = applicationMailbox();
  runOnThreadPool([this, alive, mailbox, preset] {
    auto env = buildPresetEnvironment(preset, {});
    mailbox->post([this, alive, env, preset] {
      if (alive.expired()) return;
      environments_[preset] = env;
      environmentPending_ = false;
      update();
    });
  });
}

void PreviewWidget::setBackground(Background b) {
  background_ = b;
  update();
}

void PreviewWidget::setTurntable(bool on) {
  if (on == turntable_.isActive()) return;
  if (on) {
    turntableLast_ = std::chrono::steady_clock::now();
    turntable_.start();
  } else {
    turntable_.stop();
  }
}

// --- Status and interaction ------------------------------------------------------

QString PreviewWidget::statusText() const {
  if (!glError_.empty()) return "preview error: " + QString::fromStdString(glError_);
  QString s;
  if (!mapNode_.empty())
    s = QString("%1 on the %2").arg(QString::fromStdString(mapNode_), headIsDefault_ || view_.empty() ? "default head" : "graph's head");
  else if (view_.empty())
    s = "the default head (select a map to see it on the head; no LafortuneView in the graph)";
  else
    s = QString::fromStdString(view_);
  s += QString(" · %1×%2 · frame %3 ms").arg(int(width() * devicePixelRatioF())).arg(int(height() * devicePixelRatioF())).arg(frameMs_, 0, 'f', 1);
  // Why there is no head yet: nothing linked, something upstream failed, or still cooking.
  // The failure to name is the first one: a failed node none of whose inputs failed.
  std::string failed;
  const Graph& g = model_.graph();
  std::vector<std::string> roots;
  if (g.hasNode(view_)) roots.push_back(view_);
  if (g.hasNode(mapNode_)) roots.push_back(mapNode_);
  for (const std::string& id : g.upstream(roots)) {
    const NodeStatus st = scheduler_.status(id);
    if (st.state != NodeState::Error) continue;
    const auto& ins = g.node(id).inputs;
    if (std::any_of(ins.begin(), ins.end(), [&](const Link& l) { return scheduler_.status(l.fromNode).state == NodeState::Error; }))
      continue;
    failed = id + ": " + st.message;
    break;
  }
  if (!hasHead_) {
    if (!view_.empty() && mapNode_.empty() && !graphHasHead()) s += " · no head: link a mesh and its frames (TangentBake) to this node";
    else if (!failed.empty()) s += " · no head: " + QString::fromStdString(failed);
    else s += " · cooking the head…";
  } else if (!mapNode_.empty()) {
    if (!mapValue()) s += failed.empty() ? " · cooking the map…" : " · no map: " + QString::fromStdString(failed);
  } else if (!hasNormals_ && !inputValue("normals")) {
    if (!linked("normals")) s += view_.empty() ? "" : " · no normal map linked: the head is shown flat";
    else if (!failed.empty()) s += " · no face map: " + QString::fromStdString(failed);
    else s += " · cooking the face map…";
  }
  bool proxy = g.hasNode(mapNode_) && scheduler_.isProxy(mapNode_);
  if (g.hasNode(view_))
    for (const Link& l : g.node(view_).inputs) proxy = proxy || scheduler_.isProxy(l.fromNode);
  if (proxy) s += " · quarter-resolution proxy, refining…";
  if (!environmentError_.empty()) s += " · " + QString::fromStdString(environmentError_);
  else if (!lightingReady() || environmentPending_) s += " · preparing the environment…";
  return s;
}

void PreviewWidget::setParams(std::initializer_list<std::pair<const char*, ParamValue>> values, int mergeKey) {
  if (!model_.graph().hasNode(view_)) {
    // The default head's camera and light are the viewer's own.
    for (const auto& [name, v] : values) viewerParams_.set(name, v);
    update();
    return;
  }
  std::vector<std::pair<std::string, ParamValue>> list;
  for (const auto& [name, v] : values) list.emplace_back(name, v);
  model_.setParams(view_, list, mergeKey);
}

void PreviewWidget::mousePressEvent(QMouseEvent* e) {
  lastMouse_ = e->pos();
  dragButton_ = (e->button() == Qt::RightButton || e->modifiers() & Qt::ShiftModifier) ? Qt::RightButton : Qt::LeftButton;
}

void PreviewWidget::mouseMoveEvent(QMouseEvent* e) {
  if (dragButton_ == Qt::NoButton) return;
  const QPoint d = e->pos() - lastMouse_;
  lastMouse_ = e->pos();
  const ParamSet& p = viewParams();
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
  if (model_.graph().hasNode(view_)) model_.endMerge();
}

void PreviewWidget::wheelEvent(QWheelEvent* e) {
  const double dist = viewParams().getFloat("distance");
  setParams({{"distance", std::clamp(dist * std::pow(0.999, e->angleDelta().y()), 0.01, 100.0)}}, 5);
}

}  // namespace skg
