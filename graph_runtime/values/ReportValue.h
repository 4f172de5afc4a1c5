#pragma once
#include <nlohmann/json.hpp>

#include "../Value.h"

namespace skg {

// A JSON document a node produces (statistics, measurements); skingraph-cook
// copies it into its report.
class ReportValue final : public Value {
public:
  explicit ReportValue(nlohmann::json doc) : doc_(std::move(doc)) {}
  ValueType type() const override { return ValueType::Report; }
  std::size_t bytes() const override;
  void write(BinaryWriter& out) const override;
  static ValuePtr read(BinaryReader& in);

  const nlohmann::json& doc() const { return doc_; }

private:
  nlohmann::json doc_;
};

}  // namespace skg
