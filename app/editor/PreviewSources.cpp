#include "PreviewSources.h"

#include <mutex>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "io/ImageFile.h"
#include "mesh/DefaultHead.h"
#include "mesh/TangentBake.h"

namespace skg {

std::shared_ptr<const PreviewHead> defaultPreviewHead() {
  static std::mutex mutex;
  static std::shared_ptr<const PreviewHead> built;
  std::lock_guard lock(mutex);
  if (!built) {
    auto head = std::make_shared<PreviewHead>();
    head->mesh = makeDefaultHead();
    head->frames = bakePaperFrames(head->mesh);
    head->albedo = makeHeadAlbedo(1024, 512, 1);
    built = std::move(head);
  }
  return built;
}

namespace {

// An equirectangular radiance map from any image file: float, linear, three channels.
cv::Mat readEnvironmentFile(const std::filesystem::path& file) {
  cv::Mat image;
  try {
    // 256 MiB is a 8192 x 4096 float RGBA map: far more than the 64-texel cube needs.
    image = readImageFile(file, ColorSpace::Auto, nullptr, 256.0 * 1024 * 1024);
  } catch (const std::exception& e) {
    throw std::runtime_error("environment " + file.string() + ": " + e.what());
  }
  cv::Mat rgb;
  switch (image.channels()) {
    case 1: cv::cvtColor(image, rgb, cv::COLOR_GRAY2RGB); break;
    case 3: rgb = image; break;
    case 4: cv::cvtColor(image, rgb, cv::COLOR_RGBA2RGB); break;
    default:
      throw std::runtime_error("environment " + file.string() + ": " + std::to_string(image.channels()) +
                               " channels; an RGB (or grey) equirectangular map is needed");
  }
  if (rgb.depth() != CV_32F) rgb.convertTo(rgb, CV_32F);
  if (rgb.cols != 2 * rgb.rows)
    throw std::runtime_error("environment " + file.string() + " is " + std::to_string(rgb.cols) + "x" + std::to_string(rgb.rows) +
                             ": an equirectangular map is twice as wide as it is high");
  return rgb;
}

}  // namespace

std::shared_ptr<const PrefilteredEnvironment> buildPresetEnvironment(LightingPreset preset, const std::filesystem::path& file) {
  cv::Mat map;
  switch (preset) {
    case LightingPreset::Studio: map = studioEnvironment(512); break;
    case LightingPreset::Overcast: map = overcastEnvironment(512); break;
    case LightingPreset::File: map = readEnvironmentFile(file); break;
    default: throw std::logic_error("this lighting preset has no environment");
  }
  try {
    normaliseEnvironment(map);
    return std::make_shared<const PrefilteredEnvironment>(prefilterEnvironment(map, 64));
  } catch (const std::invalid_argument& e) {
    if (preset != LightingPreset::File) throw;
    throw std::runtime_error("environment " + file.string() + ": " + e.what());
  }
}

}  // namespace skg
