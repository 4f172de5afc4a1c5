#include "LightRig.h"

#include <cmath>
#include <stdexcept>

#include <opencv2/core.hpp>

namespace skg {

std::vector<glm::vec3> turntableDirections(const TurntableRig& rig) {
  std::vector<glm::vec3> dirs;
  const double elev = rig.elevationDeg * CV_PI / 180.0;
  for (int i = 0; i < rig.count; ++i) {
    const double step = 2.0 * CV_PI * i / rig.count;
    const double az = rig.startAzimuthDeg * CV_PI / 180.0 + (rig.clockwise ? -step : step);
    dirs.emplace_back(std::cos(elev) * std::cos(az), std::cos(elev) * std::sin(az), std::sin(elev));
  }
  return dirs;
}

double lightConditioning(const std::vector<glm::vec3>& directions) {
  if (directions.size() < 3) return 0.0;
  cv::Mat L(static_cast<int>(directions.size()), 3, CV_64F);
  for (int i = 0; i < L.rows; ++i) {
    const glm::vec3 d = glm::normalize(directions[i]);
    L.at<double>(i, 0) = d.x;
    L.at<double>(i, 1) = d.y;
    L.at<double>(i, 2) = d.z;
  }
  cv::Mat w;
  cv::SVD::compute(L, w, cv::SVD::NO_UV);
  return w.at<double>(0) > 0 ? w.at<double>(2) / w.at<double>(0) : 0.0;
}

void checkLightSet(const std::vector<glm::vec3>& directions, const std::vector<std::string>& names) {
  auto nameOf = [&](std::size_t i) { return i < names.size() && !names[i].empty() ? names[i] : "light " + std::to_string(i); };
  if (directions.size() < 3)
    throw std::runtime_error("photometric stereo needs at least 3 lights, got " + std::to_string(directions.size()));
  for (std::size_t i = 0; i < directions.size(); ++i) {
    const float len = glm::length(directions[i]);
    if (!std::isfinite(len) || len < 1e-6f) throw std::runtime_error(nameOf(i) + ": the light direction is zero or not finite");
  }
  // Conditioning below 0.05 amplifies image noise more than 20 times into the normals.
  const double c = lightConditioning(directions);
  if (c < 0.05) {
    throw std::runtime_error("the light directions are (nearly) coplanar or repeated (conditioning " + std::to_string(c) +
                             " < 0.05): the normals cannot be determined; spread the lights in azimuth and elevation");
  }
}

}  // namespace skg
