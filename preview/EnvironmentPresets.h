#pragma once
// The preview's built-in lighting: environments made in code (no HDR file
// ships with SkinGraph) and the light sets that go with them. Every
// environment, built in or loaded, is scaled so that its brightest
// irradiance is 1, the irradiance of the LafortuneView node's default light
// head-on: switching presets changes the light's shape, not the exposure.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace skg {

enum class LightingPreset {
  Graph,     // the LafortuneView node's own lights, no environment (the paper's set-up)
  Studio,    // three soft boxes (key, fill, rim) in a dark room
  Overcast,  // a CIE standard overcast sky over grey ground
  Flash,     // one point light at the camera, no environment
  File,      // an equirectangular HDR or EXR chosen by the user
};

const std::vector<std::string>& lightingPresetNames();  // in enum order: graph, studio, overcast, flash, file
LightingPreset lightingPresetFromName(const std::string& name);  // throws std::invalid_argument naming the choices

// Equirectangular (width x width / 2) linear RGB environments, EnvironmentLighting.h's frame.
cv::Mat studioEnvironment(int width = 512);
cv::Mat overcastEnvironment(int width = 512);

// Scales the map in place so that its largest irradiance over all directions is `peak`; returns the factor.
double normaliseEnvironment(cv::Mat& equirect, double peak = 1.0);

}  // namespace skg
