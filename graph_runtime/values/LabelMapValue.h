#pragma once
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "../Value.h"

namespace skg {

// A region index per texel (CV_32SC1; -1 = no region) and the region names,
// indexed by label.
class LabelMapValue final : public Value {
public:
  LabelMapValue(cv::Mat labels, std::vector<std::string> names);
  ValueType type() const override { return ValueType::LabelMap; }
  std::size_t bytes() const override;
  void write(BinaryWriter& out) const override;
  static ValuePtr read(BinaryReader& in);

  const cv::Mat& labels() const { return labels_; }
  const std::vector<std::string>& names() const { return names_; }
  static constexpr int kNone = -1;

private:
  cv::Mat labels_;
  std::vector<std::string> names_;
};

}  // namespace skg
