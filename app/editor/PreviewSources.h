#pragma once
// What the 3D preview shows when the graph does not provide it: the default
// head (DefaultHead's mesh, the paper's frames and its albedo, as a graph
// without a LafortuneView would cook them) and the lighting presets'
// environments. Both are built off the UI thread (runOnThreadPool) and
// uploaded by the preview when they arrive.

#include <filesystem>
#include <memory>

#include <opencv2/core.hpp>

#include "graph_runtime/values/MeshValue.h"
#include "graph_runtime/values/TangentFramesValue.h"
#include "preview/EnvironmentLighting.h"
#include "preview/EnvironmentPresets.h"

namespace skg {

struct PreviewHead {
  MeshData mesh;
  TangentFramesData frames;
  cv::Mat albedo;  // linear RGBA float
};

// The default head with DefaultHead's default parameters, its albedo at
// 1024 x 512; built on the first call (any thread; others wait), then shared.
std::shared_ptr<const PreviewHead> defaultPreviewHead();

// The environment of a preset (Studio, Overcast, or File read from `file`),
// normalised and prefiltered. Throws std::runtime_error naming the file and
// what is wrong with it (unreadable, not an image, wrong size, negative or
// non-finite radiance); Graph and Flash have no environment (logic_error).
std::shared_ptr<const PrefilteredEnvironment> buildPresetEnvironment(LightingPreset preset, const std::filesystem::path& file);

}  // namespace skg
