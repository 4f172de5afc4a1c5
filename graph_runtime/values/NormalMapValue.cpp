#include "NormalMapValue.h"

#include <stdexcept>

#include "../BinaryIO.h"

namespace skg {

NormalMapValue::NormalMapValue(cv::Mat normals, cv::Mat mask) : normals_(std::move(normals)), mask_(std::move(mask)) {
  if (normals_.empty() || normals_.type() != CV_32FC3)
    throw std::invalid_argument("NormalMap values must be non-empty float32 3-channel images");
  if (!mask_.empty() && (mask_.type() != CV_8UC1 || mask_.size() != normals_.size()))
    throw std::invalid_argument("a NormalMap's mask must be 8-bit, one channel, and the size of the normals");
}

std::size_t NormalMapValue::bytes() const {
  return normals_.total() * normals_.elemSize() + mask_.total() * mask_.elemSize();
}

void NormalMapValue::write(BinaryWriter& out) const {
  out.mat(normals_);
  out.mat(mask_);
}

ValuePtr NormalMapValue::read(BinaryReader& in) {
  cv::Mat n = in.mat();
  cv::Mat m = in.mat();
  return std::make_shared<NormalMapValue>(std::move(n), std::move(m));
}

}  // namespace skg
