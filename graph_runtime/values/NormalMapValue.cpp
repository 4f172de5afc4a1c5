#include "NormalMapValue.h"

#include <stdexcept>
#include <string>

#include "../BinaryIO.h"
#include "../TileGrid.h"

namespace skg {

const char* normalSpaceName(NormalSpace space) { return space == NormalSpace::Tangent ? "tangent (MikkTSpace)" : "texture"; }

NormalMapValue::NormalMapValue(cv::Mat normals, cv::Mat mask, NormalSpace space)
    : normals_(std::move(normals)), mask_(std::move(mask)), space_(space) {
  if (space_ != NormalSpace::Texture && space_ != NormalSpace::Tangent) throw std::invalid_argument("unknown normal-map space");
  if (normals_.empty() || normals_.type() != CV_32FC3)
    throw std::invalid_argument("NormalMap values must be non-empty float32 3-channel images");
  if (!mask_.empty() && (mask_.type() != CV_8UC1 || mask_.size() != normals_.size()))
    throw std::invalid_argument("a NormalMap's mask must be 8-bit, one channel, and the size of the normals");
}

void NormalMapValue::setTileKeys(int tileSize, std::vector<Hash128> keys) {
  if (tileSize <= 0 || keys.size() != std::size_t(TileGrid{normals_.size(), tileSize}.count()))
    throw std::invalid_argument("a NormalMap's tile keys must cover its tile grid");
  tileSize_ = tileSize;
  tileKeys_ = std::move(keys);
}

std::size_t NormalMapValue::bytes() const {
  return normals_.total() * normals_.elemSize() + mask_.total() * mask_.elemSize();
}

void NormalMapValue::write(BinaryWriter& out) const {
  out.mat(normals_);
  out.mat(mask_);
  out.u32(static_cast<std::uint32_t>(space_));
}

ValuePtr NormalMapValue::read(BinaryReader& in) {
  cv::Mat n = in.mat();
  cv::Mat m = in.mat();
  const std::uint32_t space = in.u32();
  if (space > 1) throw std::runtime_error("unknown normal-map space " + std::to_string(space));
  return std::make_shared<NormalMapValue>(std::move(n), std::move(m), static_cast<NormalSpace>(space));
}

}  // namespace skg
