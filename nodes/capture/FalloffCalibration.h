#pragma once
// The diffuse fall-off exponent of a capture, chosen from the capture itself.
//
// RobustPixel.h models a pixel as I_i = rho * max(0, n . l_i)^gamma. gamma is
// a property of the material, not of the pixel, so it is fitted once per
// capture: for a sample of solved pixels, usable samples are held out one at
// a time, the pixel is re-solved without the held-out sample, and that sample
// is predicted. The exponent whose median relative prediction error is lowest
// wins. Prediction, not the fit's own residual, is the criterion because with
// few lights (the paper's 8) a pixel's three free parameters absorb a wrong
// model and the residual cannot tell exponents apart; held-out samples can.

#include <vector>

#include <glm/glm.hpp>

namespace skg {

struct RobustOptions;

// The samples of the pixels the calibration looks at: pixel p's n samples are
// I[p * n .. p * n + n), under lights L[p * n ..] (per-pixel directions, any
// fall-off folded into the vectors' lengths) or, when every pixel sees the
// same unit directions and there are at most 12 (SubsetInverses::kMaxLights),
// under `directional` (L empty): then the fast solver is used.
struct CalibrationSamples {
  int lights = 0;
  std::vector<glm::vec3> L;
  std::vector<float> I;
  std::vector<glm::vec3> directional;
  int pixels() const { return lights ? static_cast<int>(I.size()) / lights : 0; }
};

struct FalloffCalibration {
  double exponent = 1.0;
  std::vector<double> candidates;  // the exponents tried
  std::vector<double> error;       // median relative prediction error of each
};

// Tries exponents 1, 1 + step, ... up to options.maxFalloffExponent and refines
// the best by a parabola through it and its neighbours. With fewer than 32
// pixels it keeps Lambert's law (exponent 1).
FalloffCalibration calibrateFalloffExponent(const CalibrationSamples& samples, const RobustOptions& options);

}  // namespace skg
