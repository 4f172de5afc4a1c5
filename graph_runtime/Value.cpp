#include "Value.h"

#include <array>
#include <stdexcept>

#include "BinaryIO.h"
#include "values/ImageValue.h"
#include "values/LabelMapValue.h"
#include "values/MeshValue.h"
#include "values/NormalMapValue.h"
#include "values/PhotoSetValue.h"
#include "values/ReportValue.h"
#include "values/TangentFramesValue.h"

namespace skg {
namespace {

struct TypeEntry {
  ValueType type;
  std::string_view name;
  ValuePtr (*read)(BinaryReader&);
};

constexpr std::array<TypeEntry, 7> kTypes{{
    {ValueType::Image, "Image", &ImageValue::read},
    {ValueType::NormalMap, "NormalMap", &NormalMapValue::read},
    {ValueType::PhotoSet, "PhotoSet", &PhotoSetValue::read},
    {ValueType::LabelMap, "LabelMap", &LabelMapValue::read},
    {ValueType::Mesh, "Mesh", &MeshValue::read},
    {ValueType::TangentFrames, "TangentFrames", &TangentFramesValue::read},
    {ValueType::Report, "Report", &ReportValue::read},
}};

const TypeEntry& entry(ValueType type) {
  for (const auto& e : kTypes)
    if (e.type == type) return e;
  throw std::logic_error("unregistered value type");
}

}  // namespace

std::string_view valueTypeName(ValueType type) { return entry(type).name; }

std::optional<ValueType> valueTypeFromName(std::string_view name) {
  for (const auto& e : kTypes)
    if (e.name == name) return e.type;
  return std::nullopt;
}

const std::vector<ValueType>& allValueTypes() {
  static const std::vector<ValueType> all = [] {
    std::vector<ValueType> v;
    for (const auto& e : kTypes) v.push_back(e.type);
    return v;
  }();
  return all;
}

void writeValue(BinaryWriter& out, const Value& value) {
  out.u32(static_cast<std::uint32_t>(value.type()));
  value.write(out);
}

ValuePtr readValue(BinaryReader& in) {
  const std::uint32_t tag = in.u32();
  for (const auto& e : kTypes)
    if (static_cast<std::uint32_t>(e.type) == tag) return e.read(in);
  throw std::runtime_error("corrupt data: unknown value type tag " + std::to_string(tag));
}

}  // namespace skg
