#include "RenderSession.h"

namespace skg {
namespace {

// True when `current` is the value last uploaded (same object, still alive).
bool same(const std::weak_ptr<const Value>& last, const ValuePtr& current) {
  const ValuePtr l = last.lock();
  return l && l == current;
}

}  // namespace

RenderSession& RenderSession::instance() {
  static RenderSession session;
  return session;
}

cv::Mat RenderSession::render(const Inputs& in, const PreviewSettings& s, GLBackend backend) {
  std::lock_guard lock(mutex_);
  if (!context_ || backend != backend_) {
    releaseLocked();
    context_ = createHeadlessContext(backend);
    backend_ = backend;
    renderer_ = std::make_unique<PreviewRenderer>(context_->procLoader());
  }
  context_->makeCurrent();
  if (!same(mesh_, in.mesh) || !same(frames_, in.frames)) {
    renderer_->setMesh(in.mesh->mesh(), in.frames->frames());
    mesh_ = in.mesh;
    frames_ = in.frames;
  }
  if (in.normals && !same(normals_, in.normals)) {
    renderer_->setNormalMap(in.normals->normals());
    normals_ = in.normals;
  } else if (!in.normals && !normals_.expired()) {
    renderer_->setNormalMap(cv::Mat(1, 1, CV_32FC3, cv::Scalar(0, 0, 1)));
    normals_.reset();
  }
  if (in.albedo && !same(albedo_, in.albedo)) {
    renderer_->setAlbedo(in.albedo->image().channels() >= 3 ? in.albedo->image() : cv::Mat());
    albedo_ = in.albedo;
  } else if (!in.albedo && !albedo_.expired()) {
    renderer_->setAlbedo(cv::Mat(1, 1, CV_32FC3, cv::Scalar(1, 1, 1)));
    albedo_.reset();
  }
  cv::Mat out = renderer_->render(s);
  context_->doneCurrent();
  return out;
}

void RenderSession::release() {
  std::lock_guard lock(mutex_);
  releaseLocked();
}

void RenderSession::releaseLocked() {
  // The renderer's GL objects are deleted with their own context current:
  // deleting them with none current does nothing, and with another current
  // (the editor's) would delete that context's objects of the same names.
  if (context_ && renderer_) {
    try {
      context_->makeCurrent();
      renderer_.reset();
      context_->doneCurrent();
    } catch (const std::exception&) {
      // The context is gone already; destroying it below frees its objects.
    }
  }
  renderer_.reset();
  context_.reset();
  mesh_.reset();
  frames_.reset();
  normals_.reset();
  albedo_.reset();
}

int RenderSession::uploads() {
  std::lock_guard lock(mutex_);
  return renderer_ ? renderer_->uploads() : 0;
}

std::string RenderSession::description() {
  std::lock_guard lock(mutex_);
  return context_ ? context_->description() : "no context yet";
}

}  // namespace skg
