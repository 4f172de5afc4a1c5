#pragma once
#include <opencv2/core.hpp>

#include "../Value.h"

namespace skg {

// A float32 image of 1-4 channels, linear colour (never sRGB-encoded in memory).
class ImageValue final : public Value {
public:
  explicit ImageValue(cv::Mat image);  // throws std::invalid_argument unless CV_32FC1..4
  ValueType type() const override { return ValueType::Image; }
  std::size_t bytes() const override;
  void write(BinaryWriter& out) const override;
  static ValuePtr read(BinaryReader& in);

  const cv::Mat& image() const { return image_; }

private:
  cv::Mat image_;
};

}  // namespace skg
