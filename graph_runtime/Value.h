#pragma once
// Values carried by ports. A Value is immutable once a node has produced it:
// it is shared (std::shared_ptr<const Value>) between the cache, downstream
// nodes and viewers without copying, and never written to again.

#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace skg {

enum class ValueType {
  Image,          // float32, 1-4 channels
  NormalMap,      // unit float3 + optional mask
  PhotoSet,       // N photographs with their lights
  LabelMap,       // region index per texel + region names
  Mesh,           // positions, normals, one UV set, triangles
  TangentFrames,  // per-vertex dU, dV, N_uv
  Report,         // a JSON document (statistics, measurements)
};

std::string_view valueTypeName(ValueType type);
std::optional<ValueType> valueTypeFromName(std::string_view name);
const std::vector<ValueType>& allValueTypes();

class BinaryWriter;
class BinaryReader;

class Value {
public:
  virtual ~Value() = default;
  virtual ValueType type() const = 0;
  // Bytes held by this value (pixel and vertex storage dominate); the cache
  // budget is accounted in these.
  virtual std::size_t bytes() const = 0;
  // Binary form for the on-disk cache; readValue() below is the inverse.
  virtual void write(BinaryWriter& out) const = 0;
};

using ValuePtr = std::shared_ptr<const Value>;

void writeValue(BinaryWriter& out, const Value& value);
// Throws std::runtime_error on malformed data.
ValuePtr readValue(BinaryReader& in);

}  // namespace skg
