#pragma once
#include <cstdint>

#include <vector>

#include <opencv2/core.hpp>

#include "../Hash.h"
#include "../Value.h"

namespace skg {

// Which frame a normal map's vectors are in (docs/interop.md):
// - Texture: the paper's UV-aligned texture space: x along +u, y along +v
//   (toward the top image row, OpenGL "green up"), z out of the surface.
//   Captures, growth and assembly make these; SkinGraph's paper basis shades them.
// - Tangent: a MikkTSpace tangent-space map baked onto a mesh's UV atlas,
//   the convention of Blender, Unreal, Unity, Substance, Marmoset and glTF.
enum class NormalSpace : std::uint32_t { Texture = 0, Tangent = 1 };
const char* normalSpaceName(NormalSpace space);  // "texture" or "tangent (MikkTSpace)"

// Unit normals as float32 xyz in the image frame (x right, y up, z toward the
// camera), with an optional 8-bit mask (non-zero = valid). Outside the mask the
// normal is (0, 0, 1) by convention.
class NormalMapValue final : public Value {
public:
  // normals: CV_32FC3; mask: empty or CV_8UC1 of the same size. Throws otherwise.
  NormalMapValue(cv::Mat normals, cv::Mat mask = {}, NormalSpace space = NormalSpace::Texture);
  ValueType type() const override { return ValueType::NormalMap; }
  std::size_t bytes() const override;
  void write(BinaryWriter& out) const override;
  static ValuePtr read(BinaryReader& in);

  const cv::Mat& normals() const { return normals_; }
  const cv::Mat& mask() const { return mask_; }
  bool hasMask() const { return !mask_.empty(); }
  NormalSpace space() const { return space_; }

  // Content keys of the map's square tiles (row-major over the tile grid),
  // when the node that made it knows them (ComputeContext.h, "Partial
  // results"): a consumer that works tile by tile can then tell which tiles
  // changed since its last compute. Set once, before the value is shared;
  // not kept in the disk cache (a map read back has none, and consumers
  // then recompute in full).
  void setTileKeys(int tileSize, std::vector<Hash128> keys);
  int tileSize() const { return tileSize_; }
  const std::vector<Hash128>& tileKeys() const { return tileKeys_; }

private:
  cv::Mat normals_;
  cv::Mat mask_;
  NormalSpace space_;
  int tileSize_ = 0;
  std::vector<Hash128> tileKeys_;
};

}  // namespace skg
