// The bad-input corpus (BadInputCorpus.h): several hundred broken inputs, each
// cooked by the real skingraph-cook; every one must end in a clean error.
// The closing line of each test gives its category's counts.
#include <iostream>

#include <gtest/gtest.h>

#include "BadInputCorpus.h"
#include "support/TestPaths.h"

using namespace skg::test;

namespace {

void expectAllClean(const std::string& category, const std::vector<BadInputCase>& cases, const TempDir& dir,
                    std::size_t atLeast) {
  EXPECT_GE(cases.size(), atLeast) << "the corpus shrank";
  const CorpusTally t = runCorpus(cases, dir / "run");
  std::cout << t.summary(category) << "\n";
  EXPECT_EQ(t.tried, static_cast<int>(cases.size()));
  EXPECT_EQ(t.clean, t.tried);
  for (const std::string& f : t.failures) ADD_FAILURE() << f;
}

}  // namespace

TEST(BadInputCorpus, GraphFiles) {
  TempDir dir;
  expectAllClean("graph files", graphFileCases(dir / "cases"), dir, 100);
}

TEST(BadInputCorpus, EveryParameterOfEveryNodeType) {
  TempDir dir;
  expectAllClean("parameters", parameterCases(dir / "cases"), dir, 150);
}

TEST(BadInputCorpus, CommandLines) {
  TempDir dir;
  expectAllClean("command lines", commandLineCases(dir / "cases"), dir, 40);
}

TEST(BadInputCorpus, Images) {
  TempDir dir;
  expectAllClean("images", imageCases(dir / "cases"), dir, 40);
}

TEST(BadInputCorpus, PhotoSets) {
  TempDir dir;
  expectAllClean("photo sets", photoSetCases(dir / "cases"), dir, 30);
}

TEST(BadInputCorpus, Meshes) {
  TempDir dir;
  expectAllClean("meshes", meshCases(dir / "cases"), dir, 20);
}
