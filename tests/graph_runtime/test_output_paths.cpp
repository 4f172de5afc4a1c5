// The output sandbox (OutputPaths.h) and JSON text that always dumps (JsonText.h).
#include <gtest/gtest.h>

#include "graph_runtime/Graph.h"
#include "graph_runtime/JsonText.h"
#include "graph_runtime/OutputPaths.h"
#include "support/TestNodes.h"
#include "support/TestPaths.h"

using namespace skg;
namespace fs = std::filesystem;

TEST(OutputPaths, RelativePathsStayInsideTheRootAndAreCleaned) {
  const OutputPolicy policy{"/work/out"};
  EXPECT_EQ(resolveSandboxedOutput(policy, "face.png"), fs::path("/work/out/face.png"));
  EXPECT_EQ(resolveSandboxedOutput(policy, "maps/./face.exr"), fs::path("/work/out/maps/face.exr"));
  // ".." that stays inside is cleaned away before the kernel sees the path.
  EXPECT_EQ(resolveSandboxedOutput(policy, "maps/../face.png"), fs::path("/work/out/face.png"));
  EXPECT_EQ(resolveSandboxedOutput(policy, "/work/out/abs_inside.png"), fs::path("/work/out/abs_inside.png"));
}

TEST(OutputPaths, AbsolutePathsAndDotDotThatLeaveTheRootAreRefused) {
  const OutputPolicy policy{"/work/out"};
  for (const char* bad : {"../escape.png", "maps/../../escape.png", "/home/artist/.bashrc", "/work/outside.png",
                          "/work/out/../x.png", "/work/out2/x.png", "..", "."}) {
    try {
      resolveSandboxedOutput(policy, bad);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
  // The user, not the graph, may allow it.
  const OutputPolicy open{"/work/out", true};
  EXPECT_EQ(resolveSandboxedOutput(open, "../escape.png"), fs::path("/work/escape.png"));
  EXPECT_EQ(resolveSandboxedOutput(open, "/tmp/x.png"), fs::path("/tmp/x.png"));
}

TEST(OutputPaths, WithoutAnOutputFolderTheWorkingFolderIsTheRoot) {
  const OutputPolicy policy{};
  EXPECT_EQ(resolveSandboxedOutput(policy, "a.png"), fs::current_path() / "a.png");
  EXPECT_THROW(resolveSandboxedOutput(policy, "../a.png"), std::runtime_error);
}

TEST(OutputPaths, TwoWritersOfOneFileAreNamedBothEvenThroughALink) {
  NodeRegistry registry;
  test::registerTestNodes(registry);
  Graph g(registry);
  for (const char* id : {"s1", "s2", "s3", "s4"}) g.addNode("Sink", id);
  g.setParamJson("s1", "path", "a.txt");
  g.setParamJson("s2", "path", "./sub/../a.txt");
  g.setParamJson("s3", "path", "link.txt");
  g.setParamJson("s4", "path", "b.txt");
  test::TempDir dir;
  fs::create_symlink("b.txt", dir / "link.txt");
  const auto problems = outputPathProblems(g, {"s1", "s2", "s3", "s4"}, OutputPolicy{dir.path()});
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_NE(problems[0].find("'s1'"), std::string::npos) << problems[0];
  EXPECT_NE(problems[0].find("'s2'"), std::string::npos) << problems[0];
  EXPECT_NE(problems[1].find("'s3'"), std::string::npos) << problems[1];
  EXPECT_NE(problems[1].find("'s4'"), std::string::npos) << problems[1];
  // Distinct paths are fine.
  EXPECT_TRUE(outputPathProblems(g, {"s1", "s4"}, OutputPolicy{dir.path()}).empty());
}

TEST(JsonText, InvalidUtf8BytesBecomeVisibleEscapesAndValidTextIsKept) {
  EXPECT_EQ(escapeInvalidUtf8("plain"), "plain");
  EXPECT_EQ(escapeInvalidUtf8("caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x99\x82"), "caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x99\x82");
  EXPECT_EQ(escapeInvalidUtf8("out\xFF.png"), "out\\xff.png");
  EXPECT_EQ(escapeInvalidUtf8("\xC3"), "\\xc3") << "a truncated sequence";
  EXPECT_EQ(escapeInvalidUtf8("\xC0\xAF"), "\\xc0\\xaf") << "an overlong encoding";
  EXPECT_EQ(escapeInvalidUtf8("\xED\xA0\x80"), "\\xed\\xa0\\x80") << "a surrogate";
  nlohmann::json doc = {{"path", "dir\xFE/x.png"}, {"list", {"ok", "bad\x80"}}, {"key\xFF", 1}};
  EXPECT_THROW((void)doc.dump(), nlohmann::json::type_error) << "what the report writer had to survive";
  escapeInvalidUtf8InPlace(doc);
  const nlohmann::json back = nlohmann::json::parse(doc.dump());
  EXPECT_EQ(back["path"], "dir\\xfe/x.png");
  EXPECT_EQ(back["list"][1], "bad\\x80");
  EXPECT_EQ(back["key\\xff"], 1);
}
