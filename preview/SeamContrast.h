#pragma once
// Whether a UV seam shows in a render: the high-frequency contrast of the
// image on a band of pixels across the seam, against the same measure on a
// reference patch of skin (the cheek). A seam that shows adds contrast (a
// step in the fine structure, stretched or smeared texels on one side); one
// that does not leaves the band like any other skin. Issue #18's measure: the
// band within 20 % of the cheek.
//
// Contrast: luminance of the display-encoded image (8-bit levels), minus its
// Gaussian blur of sigma 1.5 px, RMS over the pixels of the region that lie
// at least 4 px inside the head's coverage (so the silhouette's edge is not
// counted). In levels, not relative to the local brightness: in shadow and
// under dark hair the same skin shows less contrast, and relative figures
// there are dominated by noise.

#include <vector>

#include <glm/glm.hpp>
#include <opencv2/core.hpp>

namespace skg {

struct ScreenSegment {
  glm::vec2 a, b;  // pixels, row 0 at the top
};

// The segments (3D end points with a normal) that face a camera at `eye` by
// at least `minFacing` (the cosine), projected to pixels of an image of `size`.
std::vector<ScreenSegment> projectFacingSegments(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b, const std::vector<glm::vec3>& normal,
                                                 const glm::mat4& viewProjection, const glm::vec3& eye, cv::Size size, float minFacing = 0.35f);

// Pixels within halfWidth of any segment (CV_8UC1 255).
cv::Mat segmentBand(const std::vector<ScreenSegment>& segments, cv::Size size, int halfWidth);

// displayLevels: CV_32FC3 or CV_8UC3 display-encoded colour (0..255 levels);
// covered: CV_8UC1 where the head is. Returns the RMS high-pass luminance
// over region (CV_8UC1) inside the coverage, and the pixels counted.
double highFrequencyContrast(const cv::Mat& displayLevels, const cv::Mat& covered, const cv::Mat& region, int* pixels = nullptr);

}  // namespace skg
