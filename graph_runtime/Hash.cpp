#include "Hash.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

namespace skg {
namespace {

constexpr std::uint64_t kPrimeA = 0x9E3779B185EBCA87ull;
constexpr std::uint64_t kPrimeB = 0xC2B2AE3D27D4EB4Full;
constexpr std::uint64_t kPrimeC = 0x165667B19E3779F9ull;
constexpr std::uint64_t kPrimeD = 0x85EBCA77C2B2AE63ull;

// Final avalanche: every input bit affects every output bit.
std::uint64_t avalanche(std::uint64_t x) {
  x ^= x >> 33;
  x *= 0xFF51AFD7ED558CCDull;
  x ^= x >> 33;
  x *= 0xC4CEB9FE1A85EC53ull;
  x ^= x >> 33;
  return x;
}

}  // namespace

std::string Hash128::hex() const {
  static const char* digits = "0123456789abcdef";
  std::string out(32, '0');
  for (int i = 0; i < 16; ++i) {
    out[15 - i] = digits[(hi >> (4 * i)) & 0xF];
    out[31 - i] = digits[(lo >> (4 * i)) & 0xF];
  }
  return out;
}

bool Hash128::fromHex(std::string_view text, Hash128& out) {
  if (text.size() != 32) return false;
  std::uint64_t parts[2] = {0, 0};
  for (std::size_t i = 0; i < 32; ++i) {
    const char c = text[i];
    unsigned v;
    if (c >= '0' && c <= '9') v = static_cast<unsigned>(c - '0');
    else if (c >= 'a' && c <= 'f') v = static_cast<unsigned>(c - 'a' + 10);
    else return false;
    parts[i / 16] = (parts[i / 16] << 4) | v;
  }
  out.hi = parts[0];
  out.lo = parts[1];
  return true;
}

Hasher::Hasher() : a_(kPrimeA ^ 0x53494E47ull), b_(kPrimeB ^ 0x47524150ull) {}

void Hasher::mixWord(std::uint64_t w) {
  a_ = std::rotl(a_ ^ (w * kPrimeC), 31) * kPrimeA;
  b_ = std::rotl(b_ ^ (w * kPrimeD), 27) * kPrimeB + a_;
}

void Hasher::append(const void* data, std::size_t size) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  length_ += size;
  std::size_t i = 0;
  while (pendingBytes_ != 0 && i < size) {
    pending_ |= std::uint64_t(bytes[i++]) << (8 * pendingBytes_);
    if (++pendingBytes_ == 8) {
      mixWord(pending_);
      pending_ = 0;
      pendingBytes_ = 0;
    }
  }
  for (; i + 8 <= size; i += 8) {
    std::uint64_t w;
    std::memcpy(&w, bytes + i, 8);
    mixWord(w);
  }
  for (; i < size; ++i) {
    pending_ |= std::uint64_t(bytes[i]) << (8 * pendingBytes_);
    ++pendingBytes_;
  }
}

void Hasher::append(std::string_view text) {
  append(static_cast<std::uint64_t>(text.size()));
  append(text.data(), text.size());
}

void Hasher::append(std::uint64_t value) { append(&value, sizeof value); }
void Hasher::append(std::int64_t value) { append(&value, sizeof value); }
void Hasher::append(bool value) { append(static_cast<std::uint64_t>(value ? 1 : 0)); }

void Hasher::append(double value) {
  if (value == 0.0) value = 0.0;  // fold -0.0
  if (std::isnan(value)) value = std::numeric_limits<double>::quiet_NaN();
  append(&value, sizeof value);
}

void Hasher::append(const Hash128& h) {
  append(h.hi);
  append(h.lo);
}

Hash128 Hasher::finish() const {
  std::uint64_t a = a_, b = b_;
  if (pendingBytes_ != 0) {
    a = std::rotl(a ^ (pending_ * kPrimeC), 31) * kPrimeA;
    b = std::rotl(b ^ (pending_ * kPrimeD), 27) * kPrimeB + a;
  }
  a ^= length_;
  b ^= length_ * kPrimeC;
  Hash128 h;
  h.hi = avalanche(a + b);
  h.lo = avalanche(b ^ std::rotl(a, 17));
  return h;
}

}  // namespace skg
