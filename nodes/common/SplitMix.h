#pragma once
// SplitMix64 (Steele, Lea & Flood 2014): the deterministic random source of
// procedural nodes. Same seed, same numbers on every machine and compiler,
// which std:: distributions do not promise.

#include <cstdint>

namespace skg {

// The SplitMix64 output function: a strong 64-bit mix of x.
inline std::uint64_t splitMix64(std::uint64_t x) {
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// A SplitMix64 stream.
class SplitMix {
public:
  explicit SplitMix(std::uint64_t seed) : state_(seed * 0x9E3779B97F4A7C15ull + 0xD1B54A32D192ED03ull) {}
  std::uint64_t next() {
    state_ += 0x9E3779B97F4A7C15ull;
    return splitMix64(state_);
  }
  // Uniform in [0, n); the modulo bias is below 2^-40 for the n used here.
  int below(int n) { return static_cast<int>(next() % static_cast<std::uint64_t>(n)); }

private:
  std::uint64_t state_;
};

}  // namespace skg
