#include "LabelMapValue.h"

#include <stdexcept>

#include "../BinaryIO.h"

namespace skg {

LabelMapValue::LabelMapValue(cv::Mat labels, std::vector<std::string> names)
    : labels_(std::move(labels)), names_(std::move(names)) {
  if (labels_.empty() || labels_.type() != CV_32SC1)
    throw std::invalid_argument("LabelMap values must be non-empty 32-bit integer images");
}

std::size_t LabelMapValue::bytes() const {
  std::size_t n = labels_.total() * labels_.elemSize();
  for (const auto& s : names_) n += s.size();
  return n;
}

void LabelMapValue::write(BinaryWriter& out) const {
  out.mat(labels_);
  out.u64(names_.size());
  for (const auto& s : names_) out.str(s);
}

ValuePtr LabelMapValue::read(BinaryReader& in) {
  cv::Mat labels = in.mat();
  const std::uint64_t n = in.u64();
  if (n > in.remaining()) throw std::runtime_error("corrupt data: implausible region count");
  std::vector<std::string> names;
  for (std::uint64_t i = 0; i < n; ++i) names.push_back(in.str());
  return std::make_shared<LabelMapValue>(std::move(labels), std::move(names));
}

}  // namespace skg
