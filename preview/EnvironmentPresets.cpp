#include "EnvironmentPresets.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <glm/glm.hpp>

#include "EnvironmentLighting.h"
#include "nodes/common/Parallel.h"

namespace skg {
namespace {

constexpr float kPi = 3.14159265358979f;

// A direction at `azimuthDeg` from +z (toward the default camera) turning toward +x, `elevationDeg` up.
glm::vec3 toward(float azimuthDeg, float elevationDeg) {
  const float a = glm::radians(azimuthDeg), e = glm::radians(elevationDeg);
  return {std::cos(e) * std::sin(a), std::sin(e), std::cos(e) * std::cos(a)};
}

// A rectangular soft box facing the head: `halfWidthDeg` x `halfHeightDeg`
// seen from the centre, edges feathered over a tenth of the box.
struct SoftBox {
  glm::vec3 centre;
  float halfWidthDeg, halfHeightDeg;
  glm::vec3 radiance;
  glm::vec3 at(const glm::vec3& d) const {
    const float c = glm::dot(d, centre);
    if (c <= 0.0f) return glm::vec3(0.0f);
    const glm::vec3 right = glm::normalize(glm::cross(glm::vec3(0, 1, 0), centre)), up = glm::cross(centre, right);
    const float x = glm::degrees(std::atan2(glm::dot(d, right), c)), y = glm::degrees(std::atan2(glm::dot(d, up), c));
    auto edge = [](float v, float half) { return 1.0f - glm::smoothstep(0.9f * half, 1.1f * half, std::abs(v)); };
    return radiance * edge(x, halfWidthDeg) * edge(y, halfHeightDeg);
  }
};

template <class Radiance>
cv::Mat paint(int width, Radiance&& radiance) {
  if (width < 8 || width > 16384) throw std::invalid_argument("an environment is 8 to 16384 texels wide");
  cv::Mat m(width / 2, width, CV_32FC3);
  parallelFor(cv::Range(0, m.rows), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y)
      for (int x = 0; x < m.cols; ++x) {
        const glm::vec3 r = radiance(equirectDirection((float(x) + 0.5f) / float(m.cols), (float(y) + 0.5f) / float(m.rows)));
        m.at<cv::Vec3f>(y, x) = cv::Vec3f(r.x, r.y, r.z);
      }
  });
  return m;
}

}  // namespace

const std::vector<std::string>& lightingPresetNames() {
  static const std::vector<std::string> names{"graph", "studio", "overcast", "flash", "file"};
  return names;
}

LightingPreset lightingPresetFromName(const std::string& name) {
  const auto& names = lightingPresetNames();
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) throw std::invalid_argument("lighting preset '" + name + "' is not one of graph, studio, overcast, flash, file");
  return LightingPreset(it - names.begin());
}

cv::Mat studioEnvironment(int width) {
  // Key above the camera's left, a dimmer fill at its right, a rim strip behind; a dark room, a lighter floor.
  const SoftBox boxes[] = {
      {toward(-40.0f, 30.0f), 22.0f, 16.0f, glm::vec3(12.0f, 11.6f, 11.0f)},
      {toward(70.0f, 5.0f), 15.0f, 22.0f, glm::vec3(2.6f, 2.7f, 2.9f)},
      {toward(150.0f, 20.0f), 5.0f, 28.0f, glm::vec3(9.0f)},
  };
  return paint(width, [&](const glm::vec3& d) {
    glm::vec3 r = d.y < 0.0f ? glm::vec3(0.05f) : glm::vec3(0.02f + 0.01f * d.y);
    for (const SoftBox& b : boxes) r += b.at(d);
    return r;
  });
}

cv::Mat overcastEnvironment(int width) {
  // CIE standard overcast sky, L(el) = Lz (1 + 2 sin el) / 3, slightly cool;
  // the ground reflects a fifth of the sky's mean, slightly warm.
  return paint(width, [](const glm::vec3& d) {
    if (d.y >= 0.0f) return glm::vec3(0.95f, 0.98f, 1.05f) * ((1.0f + 2.0f * d.y) / 3.0f);
    return glm::vec3(0.2f * 7.0f / 9.0f) * glm::vec3(1.05f, 1.0f, 0.92f);
  });
}

double normaliseEnvironment(cv::Mat& equirect, double peak) {
  const std::array<glm::vec3, 9> sh = irradianceSHOf(equirect);
  // The largest irradiance's channel mean over 1024 directions spread evenly on the sphere (Fibonacci).
  double largest = 0.0;
  constexpr int kDirections = 1024;
  for (int i = 0; i < kDirections; ++i) {
    const float y = 1.0f - 2.0f * (float(i) + 0.5f) / float(kDirections), r = std::sqrt(1.0f - y * y);
    const float phi = float(i) * kPi * (3.0f - std::sqrt(5.0f));
    const glm::vec3 e = irradianceAt(sh, glm::vec3(r * std::cos(phi), y, r * std::sin(phi)));
    largest = std::max(largest, double(e.x + e.y + e.z) / 3.0);
  }
  if (largest <= 0.0) throw std::invalid_argument("the environment is black: it lights nothing");
  const double factor = peak / largest;
  equirect *= factor;
  return factor;
}

}  // namespace skg
