#include <set>

#include <gtest/gtest.h>

#include "graph_runtime/Hash.h"

using namespace skg;

TEST(Hash, DeterministicAndSensitiveToEveryByte) {
  auto hashOf = [](std::string_view s) {
    Hasher h;
    h.append(s);
    return h.finish();
  };
  EXPECT_EQ(hashOf("pores"), hashOf("pores"));
  std::set<Hash128> seen;
  std::string base(37, 'a');
  seen.insert(hashOf(base));
  for (std::size_t i = 0; i < base.size(); ++i) {
    std::string s = base;
    s[i] = 'b';
    EXPECT_TRUE(seen.insert(hashOf(s)).second) << "collision flipping byte " << i;
  }
}

TEST(Hash, LengthPrefixSeparatesConcatenations) {
  Hasher a, b;
  a.append(std::string_view("ab"));
  a.append(std::string_view("c"));
  b.append(std::string_view("a"));
  b.append(std::string_view("bc"));
  EXPECT_NE(a.finish(), b.finish());
}

TEST(Hash, SplitAppendsEqualOneAppend) {
  const std::string data = "texture-space bump mapping with a measured BRDF";
  Hasher one, split;
  one.append(data.data(), data.size());
  split.append(data.data(), 5);
  split.append(data.data() + 5, 13);
  split.append(data.data() + 18, data.size() - 18);
  EXPECT_EQ(one.finish(), split.finish());
}

TEST(Hash, NegativeZeroEqualsZero) {
  Hasher a, b;
  a.append(0.0);
  b.append(-0.0);
  EXPECT_EQ(a.finish(), b.finish());
}

TEST(Hash, HexRoundTrip) {
  Hasher h;
  h.append(std::string_view("x"));
  const Hash128 v = h.finish();
  Hash128 back;
  ASSERT_TRUE(Hash128::fromHex(v.hex(), back));
  EXPECT_EQ(v, back);
  EXPECT_FALSE(Hash128::fromHex("xyz", back));
}
