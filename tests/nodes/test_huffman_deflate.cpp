// The literal-and-run zlib writer against zlib's own inflate: every input
// comes back byte for byte (random, skewed, constant, tiny, runs of every
// length, several blocks, counts that force the 15-bit limit), the size it returns is the size written, it
// declines when the capacity is too small, and its codes are complete and
// within the limit. On skewed data it must also compress to within 1 % of
// the bytes' entropy, so a valid but useless code would fail.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include "io/HuffmanDeflate.h"

using namespace skg;

namespace {

std::vector<unsigned char> deflateLiterals(const std::vector<unsigned char>& data, std::vector<std::size_t> ends = {}) {
  if (ends.empty()) ends = {data.size()};
  std::vector<unsigned char> out(data.size() + data.size() / 2 + 4096);
  const std::size_t n = zlibLiteralsAndRuns(data.data(), data.size(), ends, out.data(), out.size());
  out.resize(n);
  return out;
}

std::vector<unsigned char> inflate(const std::vector<unsigned char>& stream, std::size_t size) {
  std::vector<unsigned char> out(size + 1);
  uLongf got = static_cast<uLongf>(out.size());
  const int rc = uncompress(out.data(), &got, stream.data(), static_cast<uLong>(stream.size()));
  EXPECT_EQ(rc, Z_OK) << "zlib rejected the stream";
  out.resize(got);
  return out;
}

double entropyBytes(const std::vector<unsigned char>& data) {
  std::vector<double> count(256, 0.0);
  for (unsigned char b : data) ++count[b];
  double bits = 0;
  for (double c : count)
    if (c > 0) bits -= c * std::log2(c / double(data.size()));
  return bits / 8;
}

// Kraft's sum over the used lengths: exactly 1 for a complete code.
double kraft(const std::vector<unsigned char>& lengths) {
  double sum = 0;
  for (unsigned char l : lengths)
    if (l) sum += std::ldexp(1.0, -l);
  return sum;
}

}  // namespace

TEST(HuffmanDeflate, ZlibInflatesEveryKindOfInputToTheSameBytes) {
  std::mt19937 rng(7);
  std::vector<std::vector<unsigned char>> inputs;
  inputs.push_back({42});
  inputs.push_back({0, 255});
  inputs.push_back(std::vector<unsigned char>(100000, 128));  // one byte value only
  std::vector<unsigned char> uniform(300001);
  for (auto& b : uniform) b = static_cast<unsigned char>(rng());
  inputs.push_back(uniform);
  std::vector<unsigned char> skewed(500000);
  std::geometric_distribution<int> geometric(0.3);
  for (auto& b : skewed) b = static_cast<unsigned char>(128 + (rng() & 1 ? 1 : -1) * std::min(geometric(rng), 100));
  inputs.push_back(skewed);
  for (const auto& in : inputs) {
    const auto stream = deflateLiterals(in);
    ASSERT_FALSE(stream.empty()) << "input of " << in.size() << " bytes";
    EXPECT_EQ(inflate(stream, in.size()), in) << "input of " << in.size() << " bytes";
  }
}

TEST(HuffmanDeflate, RunsOfEveryLengthBecomeMatchesAndInflateBack) {
  // Runs of 1 to 600 equal bytes between single different bytes: every
  // length code, its extra bits, runs split at 258, and remainders of 1-2.
  std::vector<unsigned char> data;
  for (int len = 1; len <= 600; ++len) {
    data.insert(data.end(), static_cast<std::size_t>(len), static_cast<unsigned char>(len % 7));
    data.push_back(static_cast<unsigned char>(100 + len % 50));
  }
  EXPECT_EQ(inflate(deflateLiterals(data), data.size()), data);
  // A flat map's predictor output: one long run costs a few bits per 258 bytes, not a bit per byte.
  const std::vector<unsigned char> flat(1 << 20, 128);
  const auto stream = deflateLiterals(flat);
  EXPECT_EQ(inflate(stream, flat.size()), flat);
  EXPECT_LT(stream.size(), 2000u);
}

TEST(HuffmanDeflate, BlocksEachGetTheirOwnCodeAndJoinIntoOneStream) {
  // Two halves with different statistics, as the EXR ZIP predictor makes.
  std::mt19937 rng(3);
  std::vector<unsigned char> data(400000);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = i < 200000 ? static_cast<unsigned char>(rng() % 4) : static_cast<unsigned char>(200 + rng() % 50);
  const auto one = deflateLiterals(data);
  const auto two = deflateLiterals(data, {200000, data.size()});
  const auto three = deflateLiterals(data, {1, 200000, data.size()});
  EXPECT_EQ(inflate(one, data.size()), data);
  EXPECT_EQ(inflate(two, data.size()), data);
  EXPECT_EQ(inflate(three, data.size()), data);
  EXPECT_LT(two.size(), one.size() * 0.85) << "separate codes should fit each half's statistics";
}

TEST(HuffmanDeflate, CompressesSkewedBytesToWithinOnePercentOfTheirEntropy) {
  std::mt19937 rng(11);
  std::normal_distribution<double> normal(128.0, 6.0);
  std::vector<unsigned char> data(1 << 20);
  for (auto& b : data) b = static_cast<unsigned char>(std::clamp(std::lround(normal(rng)), 0L, 255L));
  const auto stream = deflateLiterals(data);
  EXPECT_EQ(inflate(stream, data.size()), data);
  const double entropy = entropyBytes(data);
  EXPECT_LT(double(stream.size()), entropy * 1.01 + 400) << "entropy " << entropy << " bytes";
  EXPECT_GT(double(stream.size()), entropy) << "no code beats the entropy";
}

TEST(HuffmanDeflate, FibonacciCountsAreLimitedToFifteenBitsAndStayComplete) {
  // Fibonacci weights give an optimal Huffman code as deep as there are symbols.
  std::vector<unsigned> counts(25);
  counts[0] = counts[1] = 1;
  for (std::size_t i = 2; i < counts.size(); ++i) counts[i] = counts[i - 1] + counts[i - 2];
  std::vector<unsigned char> lengths(counts.size());
  limitedCodeLengths(counts.data(), static_cast<int>(counts.size()), 15, lengths.data());
  const int longest = *std::max_element(lengths.begin(), lengths.end());
  EXPECT_LE(longest, 15);
  EXPECT_GT(longest, 9) << "halving should stop near the limit, not flatten the code";
  EXPECT_DOUBLE_EQ(kraft(lengths), 1.0);
  for (std::size_t i = 1; i < counts.size(); ++i) EXPECT_LE(lengths[i], lengths[i - 1]) << "a more frequent symbol never gets a longer code";

  // The same weights as bytes, through zlib.
  std::vector<unsigned char> data;
  for (std::size_t s = 0; s < counts.size(); ++s) data.insert(data.end(), counts[s], static_cast<unsigned char>(s));
  std::shuffle(data.begin(), data.end(), std::mt19937(5));
  EXPECT_EQ(inflate(deflateLiterals(data), data.size()), data);
}

TEST(HuffmanDeflate, KnownLengthsForASmallAlphabet) {
  const unsigned counts[] = {1, 1, 2, 4, 0};
  unsigned char lengths[5];
  limitedCodeLengths(counts, 5, 15, lengths);
  EXPECT_EQ(std::vector<unsigned char>(lengths, lengths + 5), (std::vector<unsigned char>{3, 3, 2, 1, 0}));
  const unsigned lone[] = {0, 0, 9};
  limitedCodeLengths(lone, 3, 7, lengths);
  EXPECT_EQ(std::vector<unsigned char>(lengths, lengths + 3), (std::vector<unsigned char>{1, 0, 1})) << "a lone symbol gets a partner";
}

TEST(HuffmanDeflate, DeclinesWhenTheStreamWouldNotFitAndReportsTheSizeWritten) {
  std::vector<unsigned char> data(10000);
  std::mt19937 rng(1);
  for (auto& b : data) b = static_cast<unsigned char>(rng());
  std::vector<unsigned char> out(20000, 0xAB);
  const std::size_t size = zlibLiteralsAndRuns(data.data(), data.size(), std::vector<std::size_t>{data.size()}, out.data(), out.size());
  ASSERT_GT(size, data.size()) << "random bytes cannot shrink";
  EXPECT_EQ(out[size], 0xAB) << "nothing is written past the size returned";
  std::vector<unsigned char> small(size - 1, 0xCD);
  EXPECT_EQ(zlibLiteralsAndRuns(data.data(), data.size(), std::vector<std::size_t>{data.size()}, small.data(), small.size()), 0u);
  EXPECT_TRUE(std::all_of(small.begin(), small.end(), [](unsigned char b) { return b == 0xCD; }));
  EXPECT_EQ(zlibLiteralsAndRuns(data.data(), 0, std::vector<std::size_t>{0}, out.data(), out.size()), 0u);
  EXPECT_EQ(zlibLiteralsAndRuns(data.data(), data.size(), std::vector<std::size_t>{5}, out.data(), out.size()), 0u) << "blocks must end at n";
}
