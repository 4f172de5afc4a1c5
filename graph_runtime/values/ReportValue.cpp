#include "ReportValue.h"

#include "../BinaryIO.h"

namespace skg {

std::size_t ReportValue::bytes() const { return doc_.dump().size(); }

void ReportValue::write(BinaryWriter& out) const { out.str(doc_.dump()); }

ValuePtr ReportValue::read(BinaryReader& in) {
  return std::make_shared<ReportValue>(nlohmann::json::parse(in.str()));
}

}  // namespace skg
