#pragma once
// A kernel's partial result (ComputeContext.h, "Partial results") held as a
// Value so the memory cache can keep and account for it. Never on a port and
// never on disk: partial results are memory-only by contract, so write()
// is unreachable and refuses loudly if a change ever routes one there.

#include <functional>
#include <stdexcept>
#include <utility>

#include "graph_runtime/ComputeContext.h"
#include "graph_runtime/Value.h"

namespace skg {

template <class T>
class PartialValue final : public Value {
public:
  PartialValue(T data, std::size_t bytes) : data_(std::move(data)), bytes_(bytes) {}
  ValueType type() const override { return ValueType::Image; }  // unused: never on a port
  std::size_t bytes() const override { return bytes_; }
  void write(BinaryWriter&) const override { throw std::logic_error("a partial result is never written to the disk cache"); }
  const T& data() const { return data_; }

private:
  T data_;
  std::size_t bytes_;
};

// The partial under `key`, or make() it and offer it to the store.
template <class T, class Make>
std::shared_ptr<const PartialValue<T>> findOrMakePartial(const ComputeContext& ctx, const Hash128& key, Make make, bool* made = nullptr) {
  if (auto found = std::dynamic_pointer_cast<const PartialValue<T>>(ctx.findPartial(key))) {
    if (made) *made = false;
    return found;
  }
  auto value = make();
  ctx.storePartial(key, value);
  if (made) *made = true;
  return value;
}

}  // namespace skg
