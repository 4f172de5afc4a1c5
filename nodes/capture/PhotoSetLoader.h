#pragma once
// Reading a photometric capture from disk: a lights.json file, the DiLiGenT
// layout, or a plain folder lit by the paper's turntable; optionally with the
// lights calibrated from a chrome sphere. Plain functions, no graph.

#include <filesystem>
#include <memory>
#include <string>

#include "LightRig.h"
#include "graph_runtime/values/PhotoSetValue.h"
#include "io/ImageFile.h"

namespace skg {

struct PhotoSetOptions {
  bool rgb = false;                          // keep RGB, else gray (BT.601 weights, as DiLiGenT's baseline)
  std::string colorSpace = "auto";           // auto | linear | srgb
  std::filesystem::path ambient;             // optional dark frame, subtracted from every photo
  TurntableRig turntable;                    // for folders without a light file
  std::filesystem::path chromeSphere;        // optional folder of mirror-ball images, one per light
  bool clipAtOne = true;                     // clip after dividing by the light intensity (DiLiGenT's preprocessing)
};

// `path` is a folder or a lights.json file. Throws std::runtime_error naming
// the file or light at fault.
std::shared_ptr<const PhotoSetValue> loadPhotoSet(const std::filesystem::path& path, const PhotoSetOptions& options);

// Light directions from mirror-ball images: the highlight's position on the
// sphere gives the normal that reflects the light into the camera (an
// orthographic camera looking down -z). The sphere is the circle fitted to the
// lit region of all images together, unless `sphereMask` (a file) is given.
std::vector<glm::vec3> calibrateChromeSphere(const std::vector<cv::Mat>& sphereImages, const cv::Mat& sphereMask);

}  // namespace skg
