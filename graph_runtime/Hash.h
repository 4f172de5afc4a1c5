#pragma once
// Content hashes that identify node outputs (see Runtime.h for the contract).
//
// A 128-bit non-cryptographic hash: collisions between honest inputs are
// astronomically unlikely at 128 bits, and nothing here defends against
// adversarial inputs (graphs are trusted). The hasher is streaming so a node's
// identity can be built from its type, version, parameters and input hashes
// without materialising them in one buffer.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

namespace skg {

struct Hash128 {
  std::uint64_t hi = 0;
  std::uint64_t lo = 0;

  std::string hex() const;
  static bool fromHex(std::string_view text, Hash128& out);
  friend bool operator==(const Hash128&, const Hash128&) = default;
  friend auto operator<=>(const Hash128&, const Hash128&) = default;
};

class Hasher {
public:
  Hasher();
  void append(const void* data, std::size_t size);
  void append(std::string_view text);   // length-prefixed, so "ab"+"c" != "a"+"bc"
  void append(std::uint64_t value);
  void append(std::int64_t value);
  void append(double value);            // -0.0 hashes as 0.0; NaNs collapse to one
  void append(bool value);
  void append(const Hash128& h);
  Hash128 finish() const;

private:
  void mixWord(std::uint64_t word);
  std::uint64_t a_, b_;
  std::uint64_t pending_ = 0;   // bytes not yet forming a full 8-byte word
  unsigned pendingBytes_ = 0;
  std::uint64_t length_ = 0;
};

struct Hash128Hasher {
  std::size_t operator()(const Hash128& h) const noexcept { return static_cast<std::size_t>(h.lo ^ (h.hi * 0x9E3779B97F4A7C15ull)); }
};

}  // namespace skg
