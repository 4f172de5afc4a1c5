#pragma once
// A procedural silicone skin mold and its photographs under the paper's
// turntable, with ground truth: the embedded default capture, and the test
// bench for photometric stereo and flattening.
//
// The height field (in pixels) sums what a skin replica shows under raking
// light: a network of furrows bounding polygonal cells (the skin's primary
// lines, from anisotropic Worley edge distance), a finer secondary network
// inside the cells, pores (pits with steep walls), long wrinkles where the
// region has them, a faint fine-grain noise, and a low-frequency dome for the
// curved mold. The character of each region follows the literature's
// descriptions of facial skin micro-relief.

#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <opencv2/core.hpp>

#include "graph_runtime/values/PhotoSetValue.h"

namespace skg {

enum class SkinRegion { Forehead, Nose, Cheek, Chin };
SkinRegion skinRegionFromName(const std::string& name);  // throws std::invalid_argument
const std::vector<std::string>& skinRegionNames();

struct MoldRelief {
  double cellSize;        // primary furrow cell diameter, px
  double cellAnisotropy;  // > 1 stretches cells along x
  double furrowDepth, furrowWidth;
  double secondaryDepth;  // finer network inside the cells
  double poreDensity;     // pores per 1000 px
  double poreRadius, poreDepth;
  double wrinkleSpacing, wrinkleDepth;  // 0 depth: none
  double grain;           // fine noise amplitude, px
};
MoldRelief reliefFor(SkinRegion region);

struct MoldOptions {
  SkinRegion region = SkinRegion::Cheek;
  int size = 256;
  double scale = 1.0;          // multiplies every feature size
  std::uint64_t seed = 1;
  double curvatureDeg = 0.0;   // tilt of the dome at the mold's edge (0 = flat mold)
};

// Height in pixels, CV_32FC1, size x size; row 0 is the top of the image.
cv::Mat moldHeight(const MoldOptions& options);
// Unit normals of a height field in the image frame (x right, y up, z to camera).
cv::Mat normalsFromHeight(const cv::Mat& height);

struct MoldLighting {
  std::vector<glm::vec3> directions;  // toward the lights
  double albedo = 0.8;
  double specular = 0.0;      // Blinn-Phong peak, added to the Lambertian term
  double shininess = 40.0;
  bool castShadows = false;
  double noise = 0.0;         // Gaussian sigma, in image units (1 = white)
  int bits = 0;               // 8 or 16: quantise; 0: float
  std::uint64_t seed = 1;
};

// Photographs of the mold (gray, linear), one per light.
std::vector<cv::Mat> photographMold(const cv::Mat& height, const cv::Mat& normals, const MoldLighting& lighting);

}  // namespace skg
