#include "ImageOps.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "nodes/common/Parallel.h"

namespace skg {
namespace {

cv::Mat fitTo(const cv::Mat& m, cv::Size size) {
  if (m.size() == size) return m;
  cv::Mat out;
  cv::resize(m, out, size, 0, 0, size.width < m.cols ? cv::INTER_AREA : cv::INTER_LINEAR);
  return out;
}

}  // namespace

cv::Mat mixByMask(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask) {
  if (a.channels() != b.channels())
    throw std::invalid_argument("'a' has " + std::to_string(a.channels()) + " channels and 'b' " + std::to_string(b.channels()));
  cv::Mat m;
  cv::extractChannel(mask, m, 0);
  m = fitTo(m, a.size());
  const cv::Mat bb = fitTo(b, a.size());
  cv::Mat out(a.size(), a.type());
  const int ch = a.channels();
  skg::parallelFor(cv::Range(0, a.rows), [&](const cv::Range& r) {
    for (int y = r.start; y < r.end; ++y) {
      const float *pa = a.ptr<float>(y), *pb = bb.ptr<float>(y), *pm = m.ptr<float>(y);
      float* po = out.ptr<float>(y);
      for (int x = 0; x < a.cols; ++x) {
        const float w = std::clamp(pm[x], 0.0f, 1.0f);
        for (int c = 0; c < ch; ++c) po[x * ch + c] = pa[x * ch + c] + (pb[x * ch + c] - pa[x * ch + c]) * w;
      }
    }
  });
  return out;
}

cv::Mat applyLevels(const cv::Mat& image, const Levels& l) {
  if (!(l.inHigh > l.inLow)) throw std::invalid_argument("levels: in_high must be above in_low");
  if (!(l.gamma > 0)) throw std::invalid_argument("levels: gamma must be positive");
  cv::Mat out = image.clone();
  const int ch = image.channels(), colour = ch == 4 ? 3 : ch;
  const float scale = static_cast<float>(1.0 / (l.inHigh - l.inLow)), inv = static_cast<float>(1.0 / l.gamma);
  const float lo = static_cast<float>(l.inLow), oLo = static_cast<float>(l.outLow), oSpan = static_cast<float>(l.outHigh - l.outLow);
  skg::parallelFor(cv::Range(0, out.rows), [&](const cv::Range& r) {
    for (int y = r.start; y < r.end; ++y) {
      float* p = out.ptr<float>(y);
      for (int x = 0; x < out.cols; ++x)
        for (int c = 0; c < colour; ++c) {
          const float t = std::clamp((p[x * ch + c] - lo) * scale, 0.0f, 1.0f);
          p[x * ch + c] = oLo + (inv == 1.0f ? t : std::pow(t, inv)) * oSpan;
        }
    }
  });
  return out;
}

cv::Mat resizeImage(const cv::Mat& image, cv::Size size, ResizeFilter filter) {
  if (size.width <= 0 || size.height <= 0) throw std::invalid_argument("resize: the size must be positive");
  cv::Mat out;
  const bool shrink = size.width < image.cols || size.height < image.rows;
  cv::resize(image, out, size, 0, 0, filter == ResizeFilter::Nearest ? cv::INTER_NEAREST : shrink ? cv::INTER_AREA : cv::INTER_LINEAR);
  return out;
}

cv::Mat packChannels(const std::vector<ChannelSource>& sources, double fill) {
  if (sources.empty() || sources.size() > 4) throw std::invalid_argument("pack: 1 to 4 channels");
  cv::Size size;
  for (const ChannelSource& s : sources)
    if (!s.image.empty()) {
      size = s.image.size();
      break;
    }
  if (size.empty()) throw std::invalid_argument("pack: no input image");
  std::vector<cv::Mat> planes;
  for (std::size_t i = 0; i < sources.size(); ++i) {
    const ChannelSource& s = sources[i];
    if (s.image.empty()) {
      planes.emplace_back(size, CV_32FC1, cv::Scalar(fill));
      continue;
    }
    if (s.channel < 0 || s.channel >= s.image.channels())
      throw std::invalid_argument("pack: channel " + std::to_string(s.channel) + " of input " + std::to_string(i) + ", which has " +
                                  std::to_string(s.image.channels()));
    cv::Mat plane;
    cv::extractChannel(s.image, plane, s.channel);
    planes.push_back(fitTo(plane, size));
  }
  cv::Mat out;
  cv::merge(planes, out);
  return out;
}

cv::Mat extractChannel(const cv::Mat& image, int channel) {
  if (channel < 0 || channel >= image.channels())
    throw std::invalid_argument("channel " + std::to_string(channel) + " of an image with " + std::to_string(image.channels()));
  cv::Mat out;
  cv::extractChannel(image, out, channel);
  return out;
}

}  // namespace skg
