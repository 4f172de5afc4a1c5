#pragma once
// One headless GL context and renderer per process, shared by LafortuneView
// computes: the GL resources are a cache, like the result cache. A mesh,
// normal map or albedo is uploaded only when a different value arrives, so a
// BRDF, light or camera edit re-renders without re-uploading anything.

#include <memory>
#include <mutex>

#include <opencv2/core.hpp>

#include "graph_runtime/values/ImageValue.h"
#include "graph_runtime/values/MeshValue.h"
#include "graph_runtime/values/NormalMapValue.h"
#include "graph_runtime/values/TangentFramesValue.h"
#include "preview/HeadlessContext.h"
#include "preview/PreviewRenderer.h"

namespace skg {

class RenderSession {
public:
  static RenderSession& instance();

  struct Inputs {
    std::shared_ptr<const MeshValue> mesh;
    std::shared_ptr<const TangentFramesValue> frames;
    std::shared_ptr<const NormalMapValue> normals;  // may be null: flat
    std::shared_ptr<const ImageValue> albedo;       // may be null: white
  };
  // Thread-safe: computes are serialised on the one context.
  cv::Mat render(const Inputs& inputs, const PreviewSettings& settings, GLBackend backend);
  // Deletes the renderer's GL objects and destroys the context, on the
  // calling thread; the next render makes a new one. Programs call it (via
  // releaseProcessResources) before they exit, while Mesa is still whole.
  void release();
  int uploads();  // for tests: how many uploads the renderer has made
  std::string description();

private:
  void releaseLocked();
  std::mutex mutex_;
  GLBackend backend_ = GLBackend::Auto;
  std::unique_ptr<HeadlessContext> context_;
  std::unique_ptr<PreviewRenderer> renderer_;
  std::weak_ptr<const Value> mesh_, frames_, normals_, albedo_;
};

}  // namespace skg
