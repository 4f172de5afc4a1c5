#include "SeamContrast.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

namespace skg {

std::vector<ScreenSegment> projectFacingSegments(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b, const std::vector<glm::vec3>& normal,
                                                 const glm::mat4& viewProjection, const glm::vec3& eye, cv::Size size, float minFacing) {
  std::vector<ScreenSegment> out;
  auto toPixel = [&](const glm::vec3& p, glm::vec2& px) {
    const glm::vec4 c = viewProjection * glm::vec4(p, 1.0f);
    if (c.w <= 0) return false;
    px = glm::vec2((c.x / c.w * 0.5f + 0.5f) * float(size.width), (0.5f - c.y / c.w * 0.5f) * float(size.height));
    return true;
  };
  for (std::size_t i = 0; i < a.size(); ++i) {
    const glm::vec3 mid = 0.5f * (a[i] + b[i]);
    if (glm::dot(normal[i], glm::normalize(eye - mid)) < minFacing) continue;
    ScreenSegment s;
    if (toPixel(a[i], s.a) && toPixel(b[i], s.b)) out.push_back(s);
  }
  return out;
}

cv::Mat segmentBand(const std::vector<ScreenSegment>& segments, cv::Size size, int halfWidth) {
  cv::Mat band(size, CV_8UC1, cv::Scalar(0));
  for (const ScreenSegment& s : segments)
    cv::line(band, cv::Point2f(s.a.x - 0.5f, s.a.y - 0.5f), cv::Point2f(s.b.x - 0.5f, s.b.y - 0.5f), cv::Scalar(255), 2 * halfWidth + 1, cv::LINE_8);
  return band;
}

double highFrequencyContrast(const cv::Mat& displayLevels, const cv::Mat& covered, const cv::Mat& region, int* pixels) {
  cv::Mat colour;
  displayLevels.convertTo(colour, CV_32FC3);
  cv::Mat channels[3];
  cv::split(colour, channels);
  // Rec. 709 weights (the image is RGB).
  const cv::Mat luminance = 0.2126f * channels[0] + 0.7152f * channels[1] + 0.0722f * channels[2];
  cv::Mat low;
  cv::GaussianBlur(luminance, low, cv::Size(0, 0), 1.5);
  const cv::Mat high = luminance - low;
  cv::Mat inside;
  cv::erode(covered, inside, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(9, 9)));
  const cv::Mat counted = inside & region;
  const int n = cv::countNonZero(counted);
  if (pixels) *pixels = n;
  if (n == 0) return 0.0;
  const cv::Scalar ms = cv::mean(high.mul(high), counted);
  return std::sqrt(ms[0]);
}

}  // namespace skg
