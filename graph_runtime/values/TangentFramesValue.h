#pragma once
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "../Value.h"

namespace skg {

// Per-vertex texture-space frames: dU = dP/du, dV = dP/dv and N_uv, unit
// length, plus the UV handedness (+1, or -1 where the UVs are mirrored).
struct TangentFramesData {
  std::string basis;  // how they were made: "paper" or "standard" (orthonormal, glTF convention)
  std::vector<glm::vec3> dU;
  std::vector<glm::vec3> dV;
  std::vector<glm::vec3> normal;
  std::vector<float> handedness;
};

class TangentFramesValue final : public Value {
public:
  explicit TangentFramesValue(TangentFramesData frames);
  ValueType type() const override { return ValueType::TangentFrames; }
  std::size_t bytes() const override;
  void write(BinaryWriter& out) const override;
  static ValuePtr read(BinaryReader& in);

  const TangentFramesData& frames() const { return frames_; }

private:
  TangentFramesData frames_;
};

}  // namespace skg
