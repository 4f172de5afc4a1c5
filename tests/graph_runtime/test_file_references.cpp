// A graph's input file references: missing ones found as the graph opens,
// and Save As into another folder rewriting relative inputs so the copy names
// the same files (outputs and absolute paths kept), checked by resolving the
// rewritten paths from the new folder and by saving and reopening the copy.
#include <gtest/gtest.h>

#include "graph_runtime/FileReferences.h"
#include "graph_runtime/GraphFile.h"
#include "graph_runtime/Runtime.h"
#include "support/TestPaths.h"

using namespace skg;
namespace fs = std::filesystem;

namespace {

NodeRegistry& registry() {
  static NodeRegistry r = [] {
    NodeRegistry reg;
    NodeTypeInfo t;
    t.name = "UsesFiles";
    t.kernel = std::make_shared<FunctionKernel>([](ComputeContext&) {});
    t.params = {ParamSpec::file("image", "", FileRole::Read, ""), ParamSpec::file("photos", "", FileRole::ReadFolder, ""),
                ParamSpec::file("out", "", FileRole::Write, "")};
    t.params[0].optionalPath = t.params[1].optionalPath = t.params[2].optionalPath = true;
    reg.add(t);
    return reg;
  }();
  return r;
}

}  // namespace

TEST(FileReferences, MissingInputsAreFoundWithWhatIsWrong) {
  test::TempDir dir;
  fs::create_directories(dir / "captures" / "mold");
  test::writeBytes(dir / "captures" / "albedo.png", "x");
  Graph g(registry());
  g.baseDir = dir.path();
  g.addNode("UsesFiles", "ok");
  g.setParamJson("ok", "image", "captures/albedo.png");
  g.setParamJson("ok", "photos", "captures/mold");
  g.setParamJson("ok", "out", "does/not/exist.png");  // an output: never "missing"
  g.addNode("UsesFiles", "bad");
  g.setParamJson("bad", "image", "captures/gone.png");
  g.setParamJson("bad", "photos", "captures/albedo.png");  // a file where a folder is wanted
  g.addNode("UsesFiles", "empty");                          // empty optional paths name nothing

  EXPECT_EQ(inputFileReferences(g).size(), 4u);
  const auto missing = missingInputFiles(g);
  ASSERT_EQ(missing.size(), 2u);
  EXPECT_EQ(missing[0].node, "bad");
  EXPECT_EQ(missing[0].param, "image");
  EXPECT_NE(describeMissing(missing[0]).find("file not found: " + (dir.path() / "captures" / "gone.png").lexically_normal().string()),
            std::string::npos)
      << describeMissing(missing[0]);
  EXPECT_EQ(missing[1].param, "photos");
  EXPECT_NE(describeMissing(missing[1]).find("is a file, not a folder"), std::string::npos) << describeMissing(missing[1]);
}

TEST(FileReferences, SaveAsElsewhereRewritesRelativeInputsToTheSameFiles) {
  test::TempDir root;
  const fs::path from = root / "shots" / "a", to = root / "library" / "faces" / "b";
  fs::create_directories(from / "captures" / "mold");
  fs::create_directories(to);
  test::writeBytes(from / "captures" / "albedo.png", "x");
  test::writeBytes(root / "shared.exr", "y");

  Graph g(registry());
  g.baseDir = from;
  g.addNode("UsesFiles", "n");
  g.setParamJson("n", "image", "captures/albedo.png");
  g.setParamJson("n", "photos", "./captures/mold");
  g.setParamJson("n", "out", "renders/head.png");
  g.addNode("UsesFiles", "abs");
  g.setParamJson("abs", "image", (root / "shared.exr").string());
  const auto changes = rebaseInputPaths(g, to);

  ASSERT_EQ(changes.size(), 2u) << "the two relative inputs; the output and the absolute path stay";
  EXPECT_EQ(g.node("n").params.getString("image"), "../../../shots/a/captures/albedo.png");
  EXPECT_EQ(g.node("n").params.getString("photos"), "../../../shots/a/captures/mold");
  EXPECT_EQ(g.node("n").params.getString("out"), "renders/head.png") << "a copy writes next to itself";
  EXPECT_EQ(g.node("abs").params.getString("image"), (root / "shared.exr").string());

  // Saved into the new folder and reopened there, nothing is missing.
  saveGraph(g, to / "b.json");
  const Graph reopened = loadGraph(to / "b.json", registry());
  EXPECT_EQ(reopened.baseDir, to);
  EXPECT_TRUE(missingInputFiles(reopened).empty());
  // Without the rewrite the copy's inputs were missing: what this fixes.
  Graph stale(registry());
  stale.baseDir = to;
  stale.addNode("UsesFiles", "n");
  stale.setParamJson("n", "image", "captures/albedo.png");
  EXPECT_EQ(missingInputFiles(stale).size(), 1u);
  // Saving into the same folder changes nothing.
  Graph same(registry());
  same.baseDir = from;
  same.addNode("UsesFiles", "n");
  same.setParamJson("n", "image", "captures/albedo.png");
  EXPECT_TRUE(rebaseInputPaths(same, from).empty());
}
