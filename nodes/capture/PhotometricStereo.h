#pragma once
// Calibrated photometric stereo: per-pixel normals and albedo from N photos
// under known lights. Plain functions on cv::Mat.
//
// Model: I_i = rho * max(0, n . L_i) per pixel (Lambertian), with the image
// already divided by the light's intensity. Least squares solves
// L g = I for g = rho n (the paper's method). The robust solver fits
// I_i = rho * max(0, n . L_i)^gamma with gamma calibrated per capture
// (RobustPixel.h, FalloffCalibration.h), per pixel without the samples the
// model cannot explain: attached and cast shadows (too dark) and highlights
// (too bright); then regularises the normals it could not trust.

#include <vector>

#include <glm/glm.hpp>
#include <opencv2/core.hpp>

#include "graph_runtime/values/PhotoSetValue.h"

namespace skg {

// Pixels of the photo set's mask that could not be solved (fewer than three
// usable samples, or no light at all) are filled from their neighbours
// (NormalInpainting.h: normals and albedo), never set flat, and have
// confidence 0.
struct PhotometricResult {
  cv::Mat normals;     // CV_32FC3 unit; (0, 0, 1) outside the mask
  cv::Mat albedo;      // CV_32FC1 or CV_32FC3 (one per photo channel); 0 outside the mask
  cv::Mat residual;    // CV_32FC1: RMS of the fit over the samples used (0 where filled)
  cv::Mat mask;        // CV_8UC1: the photo set's mask (255 everywhere without one)
  cv::Mat confidence;  // CV_32FC1: fitConfidence (NormalInpainting.h) where solved, 0 where filled or outside
  int filled = 0;      // how many pixels were filled from their neighbours
  // The robust solver's extras: the diffuse fall-off exponent it used
  // (RobustPixel.h; 1 = Lambert's law, always 1 for least squares), how many
  // samples each pixel's fit used (CV_8UC1, empty for least squares: all),
  // and how many low-confidence normals were blended with their neighbours.
  double falloffExponent = 1.0;
  cv::Mat samplesUsed;
  int regularized = 0;
};

// Least squares over every light. When all lights are directional the 3xN
// pseudo-inverse is computed once and applied to every pixel in one pass.
PhotometricResult solveLeastSquares(const PhotoSetValue& photos);

struct RobustOptions {
  // Fraction of the darkest and brightest samples left out of the first fit.
  // Defaults from sweeps on DiLiGenT (docs/capture.md): the same set is best
  // for 96 lights and for the paper's ring of 8.
  double initialDarkFraction = 0.4;
  double initialBrightFraction = 0.25;
  // Samples whose predicted shading n.L is below this are attached shadows.
  double shadowCosine = 0.15;
  // A sample is an outlier when its residual exceeds this many robust scales.
  double outlierScale = 1.5;
  // Samples whose half-vector between light and camera lies within this angle
  // of the normal sit on the specular peak; 0 disables the test.
  double highlightHalfAngleDeg = 12.0;
  // Samples at or above this value were clipped (saturated) and carry no information.
  double saturation = 0.999;
  int iterations = 3;   // classification rounds with gamma = 1 (each stops early once settled)
  int minSamples = 3;  // fewer valid samples: the pixel is flagged invalid
  // The diffuse fall-off exponent gamma of I = rho * max(0, n.l)^gamma
  // (RobustPixel.h): 0 calibrates it from the capture (FalloffCalibration.h,
  // between 1 and maxFalloffExponent); 1 is Lambert's law (the solver
  // before issue #17, with these thresholds); anything else fixes gamma.
  double falloffExponent = 0.0;
  double maxFalloffExponent = 1.4;
  int refineIterations = 2;  // classification and fixed-point rounds with gamma != 1
  // Blend each low-confidence normal with its neighbours in proportion to
  // its confidence (regularizeUnreliable, NormalInpainting.h).
  bool regularizeUnreliable = true;
};

// Per pixel: a trimmed start, then alternation between classifying each
// sample (shadow, highlight, inlier) against the current fit and re-solving
// on the inliers, under the gamma model (RobustPixel.h);
// then the unsolved pixels filled and the unreliable ones regularised.
PhotometricResult solveRobust(const PhotoSetValue& photos, const RobustOptions& options = {});

// Per-pixel light directions and fall-off for point lights (positions in
// units of the image width, origin at the image centre, y up); directional
// lights return their direction and 1.
glm::vec3 lightAt(const PhotoLight& light, float px, float py, cv::Size size, float* falloff);

// Mean angular error in degrees between two normal maps over a mask (empty = all).
double meanAngularErrorDeg(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask);

}  // namespace skg
