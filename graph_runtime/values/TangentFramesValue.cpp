#include "TangentFramesValue.h"

#include <stdexcept>

#include "../BinaryIO.h"

namespace skg {

TangentFramesValue::TangentFramesValue(TangentFramesData frames) : frames_(std::move(frames)) {
  const std::size_t n = frames_.dU.size();
  if (frames_.dV.size() != n || frames_.normal.size() != n || frames_.handedness.size() != n)
    throw std::invalid_argument("TangentFrames arrays must have one entry per vertex");
}

std::size_t TangentFramesValue::bytes() const {
  return frames_.basis.size() + frames_.dU.size() * (3 * sizeof(glm::vec3) + sizeof(float));
}

void TangentFramesValue::write(BinaryWriter& out) const {
  out.str(frames_.basis);
  out.pod(frames_.dU);
  out.pod(frames_.dV);
  out.pod(frames_.normal);
  out.pod(frames_.handedness);
}

ValuePtr TangentFramesValue::read(BinaryReader& in) {
  TangentFramesData f;
  f.basis = in.str();
  f.dU = in.pod<glm::vec3>();
  f.dV = in.pod<glm::vec3>();
  f.normal = in.pod<glm::vec3>();
  f.handedness = in.pod<float>();
  return std::make_shared<TangentFramesValue>(std::move(f));
}

}  // namespace skg
