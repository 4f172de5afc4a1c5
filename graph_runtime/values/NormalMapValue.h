#pragma once
#include <opencv2/core.hpp>

#include "../Value.h"

namespace skg {

// Unit normals as float32 xyz in the image frame (x right, y up, z toward the
// camera), with an optional 8-bit mask (non-zero = valid). Outside the mask the
// normal is (0, 0, 1) by convention.
class NormalMapValue final : public Value {
public:
  // normals: CV_32FC3; mask: empty or CV_8UC1 of the same size. Throws otherwise.
  NormalMapValue(cv::Mat normals, cv::Mat mask = {});
  ValueType type() const override { return ValueType::NormalMap; }
  std::size_t bytes() const override;
  void write(BinaryWriter& out) const override;
  static ValuePtr read(BinaryReader& in);

  const cv::Mat& normals() const { return normals_; }
  const cv::Mat& mask() const { return mask_; }
  bool hasMask() const { return !mask_.empty(); }

private:
  cv::Mat normals_;
  cv::Mat mask_;
};

}  // namespace skg
