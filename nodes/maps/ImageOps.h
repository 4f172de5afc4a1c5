#pragma once
// The small image operations a skin graph needs between its nodes, on
// float32 images (linear, 1-4 channels), as plain functions.

#include <vector>

#include <opencv2/core.hpp>

namespace skg {

// a (1 - m) + b m per texel; m is the mask's first channel, resampled to a's
// size; b is resampled to a's size. a and b need the same channel count.
cv::Mat mixByMask(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask);

// Photoshop-style levels per channel (alpha untouched):
// t = clamp((x - inLow) / (inHigh - inLow), 0, 1)^(1 / gamma), out = outLow + t (outHigh - outLow).
struct Levels {
  double inLow = 0, inHigh = 1, gamma = 1, outLow = 0, outHigh = 1;
};
cv::Mat applyLevels(const cv::Mat& image, const Levels& levels);

// Area when shrinking, bilinear or nearest when enlarging.
enum class ResizeFilter { Smooth, Nearest };
cv::Mat resizeImage(const cv::Mat& image, cv::Size size, ResizeFilter filter);

// Up to four images' chosen channels into one image (missing ones: `fill`);
// all are resampled to the first present one's size.
struct ChannelSource {
  cv::Mat image;  // empty: filled
  int channel = 0;
};
cv::Mat packChannels(const std::vector<ChannelSource>& sources, double fill);

// One channel as a one-channel image.
cv::Mat extractChannel(const cv::Mat& image, int channel);

}  // namespace skg
