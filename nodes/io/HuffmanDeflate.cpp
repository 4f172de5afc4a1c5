#include "HuffmanDeflate.h"

#include <libdeflate.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <queue>
#include <utility>
#include <vector>

namespace skg {

namespace {

constexpr int kSymbols = 286;  // literal/length alphabet: bytes 0-255, end-of-block (256), lengths 257-285
constexpr int kEndOfBlock = 256;
constexpr int kMaxCodeLength = 15;
constexpr int kMaxLengthCodeLength = 7;
// The order in which a dynamic block lists the code-length code's lengths (RFC 1951, 3.2.7).
constexpr std::array<int, 19> kLengthCodeOrder = {16, 17, 18, 0, 8, 7, 9, 6, 10, 5, 11, 4, 12, 3, 13, 2, 14, 1, 15};

// Optimal Huffman lengths of the symbols with a nonzero weight; returns the
// longest. Ties break by node index, so the lengths depend only on the weights.
int huffmanLengths(const std::vector<std::uint64_t>& weights, unsigned char* lengths) {
  using Entry = std::pair<std::uint64_t, int>;  // weight, node
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  std::vector<int> symbolOf, parent;
  for (std::size_t s = 0; s < weights.size(); ++s) {
    lengths[s] = 0;
    if (weights[s] == 0) continue;
    queue.push({weights[s], static_cast<int>(symbolOf.size())});
    symbolOf.push_back(static_cast<int>(s));
    parent.push_back(-1);
  }
  const int leaves = static_cast<int>(symbolOf.size());
  while (queue.size() > 1) {
    const Entry a = queue.top();
    queue.pop();
    const Entry b = queue.top();
    queue.pop();
    const int node = static_cast<int>(parent.size());
    parent.push_back(-1);
    parent[static_cast<std::size_t>(a.second)] = parent[static_cast<std::size_t>(b.second)] = node;
    queue.push({a.first + b.first, node});
  }
  // Parents are created after their children, so one pass from the root down gives every depth.
  std::vector<int> depth(parent.size(), 0);
  for (int node = static_cast<int>(parent.size()) - 2; node >= 0; --node)
    depth[static_cast<std::size_t>(node)] = depth[static_cast<std::size_t>(parent[static_cast<std::size_t>(node)])] + 1;
  int longest = 0;
  for (int leaf = 0; leaf < leaves; ++leaf) {
    const int d = depth[static_cast<std::size_t>(leaf)];
    lengths[symbolOf[static_cast<std::size_t>(leaf)]] = static_cast<unsigned char>(d);
    longest = std::max(longest, d);
  }
  return longest;
}

// Canonical codes for the lengths (RFC 1951, 3.2.2), bit-reversed because
// deflate sends a Huffman code's most significant bit first into an
// otherwise least-significant-first bit stream.
void canonicalCodes(const unsigned char* lengths, int symbols, std::uint32_t* codes) {
  std::array<unsigned, kMaxCodeLength + 1> count{};
  for (int s = 0; s < symbols; ++s) ++count[lengths[s]];
  count[0] = 0;
  std::array<unsigned, kMaxCodeLength + 2> next{};
  unsigned code = 0;
  for (int bits = 1; bits <= kMaxCodeLength; ++bits) {
    code = (code + count[static_cast<std::size_t>(bits - 1)]) << 1;
    next[static_cast<std::size_t>(bits)] = code;
  }
  for (int s = 0; s < symbols; ++s) {
    const int len = lengths[s];
    if (!len) {
      codes[s] = 0;
      continue;
    }
    const unsigned c = next[static_cast<std::size_t>(len)]++;
    unsigned reversed = 0;
    for (int b = 0; b < len; ++b) reversed |= ((c >> b) & 1u) << (len - 1 - b);
    codes[s] = reversed;
  }
}

// Least-significant-bit-first writer; whole 32-bit words once it holds them.
class BitWriter {
public:
  explicit BitWriter(unsigned char* out) : out_(out) {}
  // At most 32 bits at a time.
  void put(std::uint32_t value, int length) {
    acc_ |= std::uint64_t(value) << bits_;
    bits_ += length;
    if (bits_ >= 32) {
      const auto word = static_cast<std::uint32_t>(acc_);
      std::memcpy(out_, &word, 4);
      out_ += 4;
      acc_ >>= 32;
      bits_ -= 32;
    }
  }
  // Pads to a byte boundary with zero bits.
  unsigned char* finish() {
    for (; bits_ > 0; bits_ -= 8, acc_ >>= 8) *out_++ = static_cast<unsigned char>(acc_);
    bits_ = 0;
    return out_;
  }

private:
  unsigned char* out_;
  std::uint64_t acc_ = 0;
  int bits_ = 0;
};

// Deflate's length codes (RFC 1951, 3.2.5): symbol 257 + k covers lengths
// from kLengthBase[k] with kLengthExtra[k] extra bits.
constexpr std::array<int, 29> kLengthBase = {3,  4,  5,  6,  7,  8,  9,  10, 11,  13,  15,  17,  19,  23, 27,
                                             31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
constexpr std::array<int, 29> kLengthExtra = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
constexpr int kMinRun = 3, kMaxRun = 258;

// Length code index (0-28) of every match length 3-258.
const std::array<unsigned char, kMaxRun + 1>& lengthCodeOf() {
  static const std::array<unsigned char, kMaxRun + 1> table = [] {
    std::array<unsigned char, kMaxRun + 1> t{};
    for (int k = 0; k < 29; ++k)
      for (int len = kLengthBase[static_cast<std::size_t>(k)]; len <= kMaxRun && (k == 28 || len < kLengthBase[static_cast<std::size_t>(k + 1)]); ++len)
        t[static_cast<std::size_t>(len)] = static_cast<unsigned char>(k);
    return t;
  }();
  return table;
}

// The one tokenisation both passes share, so the counts that size the codes
// are exactly what is written: every byte a literal, except that a run of
// equal bytes after its first becomes matches at distance 1 (zlib's Z_RLE),
// which is what flat areas of an image turn into after the ZIP predictor.
template <class Literal, class Run>
void tokenize(const unsigned char* data, std::size_t n, Literal&& literal, Run&& run) {
  std::size_t i = 0;
  while (i < n) {
    const unsigned char b = data[i];
    literal(b);
    std::size_t j = i + 1;
    while (j < n && data[j] == b) ++j;
    std::size_t repeats = j - i - 1;
    for (; repeats >= std::size_t(kMinRun); repeats -= std::min<std::size_t>(repeats, kMaxRun))
      run(static_cast<int>(std::min<std::size_t>(repeats, kMaxRun)));
    for (; repeats > 0; --repeats) literal(b);
    i = j;
  }
}

// One block's codes and the exact number of bits it takes.
struct BlockPlan {
  std::array<unsigned char, kSymbols> lengths{};
  std::array<std::uint32_t, kSymbols> codes{};
  std::array<unsigned char, 19> lengthCodeLengths{};
  std::array<std::uint32_t, 19> lengthCodes{};
  int symbolCount = 257;     // HLIT + 257
  int distanceLength = 1;    // the one distance code (distance 1)
  int lengthCodeCount = 4;   // HCLEN + 4
  std::uint64_t bits = 0;
};

BlockPlan planBlock(const unsigned char* data, std::size_t n) {
  std::array<unsigned, kSymbols> counts{};
  std::uint64_t extraBits = 0, runs = 0;
  const auto& codeOf = lengthCodeOf();
  tokenize(
      data, n, [&](unsigned char b) { ++counts[b]; },
      [&](int len) {
        const int k = codeOf[static_cast<std::size_t>(len)];
        ++counts[static_cast<std::size_t>(257 + k)];
        extraBits += static_cast<std::uint64_t>(kLengthExtra[static_cast<std::size_t>(k)]);
        ++runs;
      });
  counts[kEndOfBlock] = 1;

  BlockPlan plan;
  limitedCodeLengths(counts.data(), kSymbols, kMaxCodeLength, plan.lengths.data());
  canonicalCodes(plan.lengths.data(), kSymbols, plan.codes.data());
  while (plan.symbolCount < kSymbols && std::any_of(plan.lengths.begin() + plan.symbolCount, plan.lengths.end(), [](unsigned char l) { return l; }))
    ++plan.symbolCount;

  // The code lengths are sent as plain code-length symbols 0-15 (no repeat codes: a block's header is a few hundred bits).
  std::array<unsigned, 19> lengthCounts{};
  for (int s = 0; s < plan.symbolCount; ++s) ++lengthCounts[plan.lengths[static_cast<std::size_t>(s)]];
  ++lengthCounts[static_cast<std::size_t>(plan.distanceLength)];
  limitedCodeLengths(lengthCounts.data(), 19, kMaxLengthCodeLength, plan.lengthCodeLengths.data());
  canonicalCodes(plan.lengthCodeLengths.data(), 19, plan.lengthCodes.data());
  plan.lengthCodeCount = 19;
  while (plan.lengthCodeCount > 4 && plan.lengthCodeLengths[static_cast<std::size_t>(kLengthCodeOrder[static_cast<std::size_t>(plan.lengthCodeCount - 1)])] == 0)
    --plan.lengthCodeCount;

  plan.bits = 3 + 5 + 5 + 4 + 3 * std::uint64_t(plan.lengthCodeCount);
  for (int s = 0; s < plan.symbolCount; ++s) plan.bits += plan.lengthCodeLengths[plan.lengths[static_cast<std::size_t>(s)]];
  plan.bits += plan.lengthCodeLengths[static_cast<std::size_t>(plan.distanceLength)];
  for (int s = 0; s < kSymbols; ++s) plan.bits += std::uint64_t(counts[static_cast<std::size_t>(s)]) * plan.lengths[static_cast<std::size_t>(s)];
  plan.bits += extraBits + runs * std::uint64_t(plan.distanceLength);
  return plan;
}

void writeBlock(BitWriter& w, const BlockPlan& plan, const unsigned char* data, std::size_t n, bool final) {
  w.put(final ? 1u : 0u, 1);
  w.put(2u, 2);  // dynamic Huffman codes
  w.put(static_cast<std::uint32_t>(plan.symbolCount - 257), 5);
  w.put(0u, 5);  // one distance code
  w.put(static_cast<std::uint32_t>(plan.lengthCodeCount - 4), 4);
  for (int k = 0; k < plan.lengthCodeCount; ++k) w.put(plan.lengthCodeLengths[static_cast<std::size_t>(kLengthCodeOrder[static_cast<std::size_t>(k)])], 3);
  auto putLength = [&](int len) { w.put(plan.lengthCodes[static_cast<std::size_t>(len)], plan.lengthCodeLengths[static_cast<std::size_t>(len)]); };
  for (int s = 0; s < plan.symbolCount; ++s) putLength(plan.lengths[static_cast<std::size_t>(s)]);
  putLength(plan.distanceLength);

  const auto& codeOf = lengthCodeOf();
  tokenize(
      data, n, [&](unsigned char b) { w.put(plan.codes[b], plan.lengths[b]); },
      [&](int len) {
        const std::size_t k = codeOf[static_cast<std::size_t>(len)];
        w.put(plan.codes[257 + k], plan.lengths[257 + k]);
        w.put(static_cast<std::uint32_t>(len - kLengthBase[k]), kLengthExtra[k]);
        w.put(0u, plan.distanceLength);  // distance code 0: distance 1
      });
  w.put(plan.codes[kEndOfBlock], plan.lengths[kEndOfBlock]);
}

}  // namespace

void limitedCodeLengths(const unsigned* counts, int symbols, int maxLength, unsigned char* lengths) {
  if (symbols <= 0) return;
  std::vector<std::uint64_t> weights(counts, counts + symbols);
  int used = 0, only = -1;
  for (int s = 0; s < symbols; ++s)
    if (weights[static_cast<std::size_t>(s)]) ++used, only = s;
  if (used < 2) {
    std::fill(lengths, lengths + symbols, 0);
    if (symbols == 1) return;
    const int first = only < 0 ? 0 : only;
    lengths[first] = 1;
    lengths[first == 0 ? 1 : 0] = 1;
    return;
  }
  // Halving keeps every used symbol's weight nonzero and flattens the
  // distribution, so the longest code shrinks towards ceil(log2(used)).
  while (huffmanLengths(weights, lengths) > maxLength)
    for (auto& w : weights)
      if (w) w = (w + 1) / 2;
}

void putZlibHeader(unsigned char* out) {
  out[0] = 0x78;  // deflate, 32 KiB window
  out[1] = 0x01;  // fastest-compression flag; (0x78 * 256 + 0x01) is a multiple of 31
}

unsigned char* putZlibTrailer(const unsigned char* data, std::size_t n, unsigned char* out) {
  const std::uint32_t adler = libdeflate_adler32(1, data, n);
  for (int k = 3; k >= 0; --k) *out++ = static_cast<unsigned char>(adler >> (8 * k));
  return out;
}

std::size_t deflateLiteralsAndRuns(const unsigned char* data, std::size_t n, bool final, unsigned char* out, std::size_t capacity) {
  if (n == 0) return 0;
  const BlockPlan plan = planBlock(data, n);
  // Not final: an empty stored block (3 header bits, padding, LEN 0 and NLEN 0xFFFF) ends it on a byte boundary.
  const std::uint64_t size = final ? (plan.bits + 7) / 8 : (plan.bits + 3 + 7) / 8 + 4;
  if (size > capacity) return 0;
  BitWriter w(out);
  writeBlock(w, plan, data, n, final);
  if (!final) w.put(0u, 3);
  unsigned char* end = w.finish();
  if (!final)
    for (unsigned char b : {0x00, 0x00, 0xFF, 0xFF}) *end++ = b;
  return static_cast<std::size_t>(end - out);
}

std::size_t zlibLiteralsAndRuns(const unsigned char* data, std::size_t n, std::span<const std::size_t> blockEnds,
                                unsigned char* out, std::size_t capacity) {
  if (n == 0 || blockEnds.empty() || blockEnds.back() != n) return 0;
  std::vector<BlockPlan> plans;
  plans.reserve(blockEnds.size());
  std::uint64_t bits = 0;
  std::size_t start = 0;
  for (std::size_t end : blockEnds) {
    if (end < start) return 0;
    plans.push_back(planBlock(data + start, end - start));
    bits += plans.back().bits;
    start = end;
  }
  const std::uint64_t size = kZlibHeaderBytes + (bits + 7) / 8 + kZlibTrailerBytes;
  if (size > capacity) return 0;

  putZlibHeader(out);
  BitWriter w(out + kZlibHeaderBytes);
  start = 0;
  for (std::size_t b = 0; b < blockEnds.size(); ++b) {
    writeBlock(w, plans[b], data + start, blockEnds[b] - start, b + 1 == blockEnds.size());
    start = blockEnds[b];
  }
  return static_cast<std::size_t>(putZlibTrailer(data, n, w.finish()) - out);
}

}  // namespace skg
