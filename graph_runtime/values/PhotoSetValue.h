#pragma once
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <opencv2/core.hpp>

#include "../Value.h"

namespace skg {

// One light of a photometric capture. Directions point from the surface toward
// the light in the image frame (x right, y up, z toward the camera), unit length.
// A point light (isPoint) instead has a position in units of the image width,
// origin at the image centre; solvers then form the direction and the
// inverse-square fall-off per pixel.
struct PhotoLight {
  glm::vec3 direction{0.0f, 0.0f, 1.0f};
  glm::vec3 intensity{1.0f};
  bool isPoint = false;
  glm::vec3 position{0.0f};
  std::string source;  // the file the photograph came from, for error messages
};

// N photographs (float32 linear, all the same size, 1 or 3 channels), already
// divided by their light's intensity, with their lights and an optional mask.
class PhotoSetValue final : public Value {
public:
  PhotoSetValue(std::vector<cv::Mat> images, std::vector<PhotoLight> lights, cv::Mat mask = {});
  ValueType type() const override { return ValueType::PhotoSet; }
  std::size_t bytes() const override;
  void write(BinaryWriter& out) const override;
  static ValuePtr read(BinaryReader& in);

  const std::vector<cv::Mat>& images() const { return images_; }
  const std::vector<PhotoLight>& lights() const { return lights_; }
  const cv::Mat& mask() const { return mask_; }
  cv::Size size() const { return images_.front().size(); }
  int channels() const { return images_.front().channels(); }

private:
  std::vector<cv::Mat> images_;
  std::vector<PhotoLight> lights_;
  cv::Mat mask_;
};

}  // namespace skg
