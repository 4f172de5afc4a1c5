// skingraph-cook as a pipeline runs it: the path rule, --version, --params,
// --only, presets by name and by override, and a report with provenance for
// every outcome.
#include <regex>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "CookCliFixture.h"
#include "io/ImageFile.h"
#include "support/TestPaths.h"

using namespace skg;
using nlohmann::json;

TEST_F(CookCli, VersionNamesTheReleaseAndTheCheckout) {
  const auto r = cook("--version");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(^skingraph-cook \d+\.\d+\.\d+( \(git [0-9a-zA-Z.\-]+\))?\n$)"))) << r.output;
  // Built from a checkout that git can read here, the build says which commit.
  const auto describe = test::runCommand("git -C '" + std::string(SKINGRAPH_SOURCE_DIR) + "' describe --always --tags 2>/dev/null");
  if (describe.exitCode == 0 && !describe.output.empty()) {
    EXPECT_NE(r.output.find("(git " + describe.output.substr(0, 7)), std::string::npos) << r.output << " vs " << describe.output;
  }
}

TEST_F(CookCli, CommandLinePathsResolveAgainstTheWorkingFolderAndGraphPathsAgainstTheGraph) {
  // A shot folder beside the graph, holding its own (smaller) image.
  std::filesystem::create_directories(dir / "shot");
  cv::Mat small(8, 8, CV_32FC3, cv::Scalar(0.25, 0.5, 0.75));
  writeImageFile(dir / "shot" / "plate.exr", small, ImageWriteOptions{BitDepth::Float, ColorSpace::Linear, false});
  for (const std::string form : {"plate.exr", "./plate.exr"}) {
    std::filesystem::remove_all(dir / "shot" / "out");
    const auto r = test::runCommand("cd " + d("shot") + " && " + test::cookExecutable().string() + " ../graph.json --set load.path=" +
                                    form + " --output-dir out --report report.json --quiet");
    ASSERT_EQ(r.exitCode, 0) << form << "\n" << r.output;
    const cv::Mat written = readImageFile(dir / "shot" / "out" / "albedo.png", ColorSpace::Linear);
    EXPECT_EQ(written.cols, 8) << form << ": the working folder's plate.exr, not one beside the graph";
    EXPECT_TRUE(std::filesystem::exists(dir / "shot" / "report.json"));
  }
  // The graph's own path ("albedo.exr") still resolves against the graph's folder.
  const auto r = test::runCommand("cd " + d("shot") + " && " + test::cookExecutable().string() + " ../graph.json --output-dir out2 --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(readImageFile(dir / "shot" / "out2" / "albedo.png", ColorSpace::Linear).cols, 16);
}

TEST_F(CookCli, ParamsFilesApplyBeforeSetAndNameTheKeyOfABadValue) {
  std::ofstream(dir / "params.json") << R"({"save.path": "from_params.png", "save.bit_depth": 8, "save_exr.path": "p.exr"})";
  auto r = cook(d("graph.json") + " --output-dir " + d("out") + " --params " + d("params.json") + " --set save_exr.path=s.exr --report " +
                d("report.json"));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  ImageReadInfo info;
  readImageFile(dir / "out" / "from_params.png", ColorSpace::Auto, &info);
  EXPECT_EQ(info.fileBits, 8) << "a number in the file is the parameter's value";
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "s.exr")) << "--set comes after --params";
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "p.exr"));
  const json overrides = report()["provenance"]["overrides"];
  ASSERT_EQ(overrides.size(), 4u);
  EXPECT_EQ(overrides[3]["from"], "--set");
  bool named = false;
  for (const json& o : overrides)
    if (o["node"] == "save" && o["param"] == "path") named = o["from"] == "--params " + (dir / "params.json").string() + " /save.path";
  EXPECT_TRUE(named) << overrides.dump();

  struct Bad {
    std::string text, expected;
  };
  for (const Bad& bad : std::vector<Bad>{{R"({"save.bit_depth": "twelve"})", "/save.bit_depth"},
                                         {R"({"nosuch.path": "x.png"})", "no node 'nosuch'"},
                                         {R"([1, 2])", "expected a JSON object"},
                                         {R"({"save.path": null})", "null is not a value"},
                                         {R"({"save.path": )", "params.json"},
                                         {R"({".path": "x"})", "expected NODE.PARAM"}}) {
    std::ofstream(dir / "params.json") << bad.text;
    r = cook(d("graph.json") + " --output-dir " + d("bad") + " --params " + d("params.json"));
    EXPECT_EQ(r.exitCode, 2) << bad.text << "\n" << r.output;
    EXPECT_NE(r.output.find("--params " + (dir / "params.json").string()), std::string::npos) << bad.text << "\n" << r.output;
    EXPECT_NE(r.output.find(bad.expected), std::string::npos) << bad.text << "\n" << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "bad" / "albedo.png"));
  }
  r = cook(d("graph.json") + " --params " + d("missing.json"));
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("missing.json: no such file"), std::string::npos) << r.output;
  r = cook(d("graph.json") + " --params /dev/zero");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("not a regular file"), std::string::npos) << r.output;
}

TEST_F(CookCli, OnlyCooksTheNamedNodesAndRefusesUnknownOnes) {
  auto r = cook(d("graph.json") + " --output-dir " + d("out") + " --only save_exr --report " + d("report.json"));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "albedo_copy.exr"));
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "albedo.png")) << "the other sink is not cooked";
  EXPECT_EQ(report()["nodes"]["save"]["status"], "skipped");
  r = cook(d("graph.json") + " --output-dir " + d("out2") + " --only=save,save_exr");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "out2" / "albedo.png"));
  r = cook(d("graph.json") + " --only save,nosuch");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("--only: no node 'nosuch'"), std::string::npos) << r.output;
  r = cook(d("graph.json") + " --only save,,save_exr");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("--only: expected NODE[,NODE...]"), std::string::npos) << r.output;
}

TEST_F(CookCli, APresetIsCookedByNameAndAStudioPresetOverridesAShippedOne) {
  // Shipped: presets/regions/nose.json.
  auto r = cook("nose --proxy 0.125 --quiet --output-dir " + d("shipped") + " --report " + d("report.json"));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(report()["provenance"]["graph"], (test::presets() / "regions" / "nose.json").string());
  EXPECT_FALSE(std::filesystem::is_empty(dir / "shipped"));

  // A studio's nose.json, first on the search path, writes under another name.
  std::filesystem::create_directories(dir / "studio");
  json studio = json::parse(test::readText(test::presets() / "regions" / "nose.json"));
  int renamed = 0;
  for (auto& node : studio["nodes"])
    if (node["type"] == "SaveImage") node["params"]["path"] = "studio_" + std::to_string(renamed++) + ".exr";
  ASSERT_GT(renamed, 0);
  std::ofstream(dir / "studio" / "nose.json") << studio.dump(2);
  r = test::runCommand("SKINGRAPH_PRESET_PATH=" + d("studio") + " " + test::cookExecutable().string() + " nose --proxy 0.125 --output-dir " +
                       d("overridden"));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "overridden" / "studio_0.exr")) << r.output;
  EXPECT_NE(r.output.find("preset 'nose' is " + (dir / "studio" / "nose.json").string()), std::string::npos) << r.output;
  EXPECT_NE(r.output.find((test::presets() / "regions" / "nose.json").string() + " has the same name and is not used"), std::string::npos)
      << r.output;

  r = cook("no_such_preset");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("no_such_preset: no such file, and no preset of that name"), std::string::npos) << r.output;
}

TEST_F(CookCli, EveryOutcomeWritesAReportWithItsProvenance) {
  // Exit 0.
  auto r = cook(d("graph.json") + " --output-dir " + d("out") + " --set save.bit_depth=8 --threads 2 --report " + d("ok.json"));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  json p = report("ok.json")["provenance"];
  EXPECT_FALSE(p["skingraph"]["version"].get<std::string>().empty());
  EXPECT_EQ(p["graph"], (dir / "graph.json").string());
  EXPECT_EQ(p["graph_hash"].get<std::string>().size(), 32u);
  EXPECT_EQ(p["threads"], 2);
  EXPECT_FALSE(p["host"].get<std::string>().empty());
  EXPECT_LE(p["started"].get<std::string>(), p["ended"].get<std::string>());
  EXPECT_TRUE(std::regex_match(p["started"].get<std::string>(), std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z)")));
  EXPECT_EQ(p["overrides"][0]["value"], "8");
  EXPECT_EQ(p["command_line"].back(), (dir / "ok.json").string());
  const std::string hash = p["graph_hash"];

  // Exit 2, invalid graph: the same graph hash.
  r = cook(d("graph.json") + " --set save.bit_depth=12 --report " + d("invalid.json"));
  EXPECT_EQ(r.exitCode, 2);
  json rep = report("invalid.json");
  EXPECT_EQ(rep["exit_code"], 2);
  EXPECT_NE(rep["error"].get<std::string>().find("bit_depth"), std::string::npos);
  EXPECT_EQ(rep["provenance"]["graph_hash"], hash);

  // Exit 2, a command line that does not parse: still a report.
  r = cook(d("graph.json") + " --threads 0 --report " + d("cli.json"));
  EXPECT_EQ(r.exitCode, 2);
  rep = report("cli.json");
  EXPECT_EQ(rep["exit_code"], 2);
  EXPECT_EQ(rep["ok"], false);
  EXPECT_NE(rep["error"].get<std::string>().find("--threads"), std::string::npos) << rep.dump();
  EXPECT_EQ(rep["provenance"]["command_line"][1], "--threads");
  r = cook("--report=" + (dir / "cli2.json").string() + " --no-such-flag");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(report("cli2.json")["error"].get<std::string>().find("--no-such-flag"), std::string::npos);

  // Exit 1, a node failed.
  writeGraph("failing.json", R"({"format":"skingraph","version":2,"nodes":[
      {"id":"load","type":"LoadImage","params":{"path":"missing.exr"}},
      {"id":"save","type":"SaveImage","params":{"path":"x.png"}}],"links":[{"from":"load.image","to":"save.image"}]})");
  r = cook(d("failing.json") + " --output-dir " + d("out3") + " --report " + d("failed.json"));
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_EQ(report("failed.json")["provenance"]["graph"], (dir / "failing.json").string());
}

TEST_F(CookCli, LongNodesReportProgressAsTextLinesOrAsJsonEvents) {
  // The nose preset's growth reports its fraction; a short interval sees it
  // (at half size it grows in about 0.2 s here, 20 ticks).
  auto r = cook("nose --proxy 0.5 --output-dir " + d("text") + " --progress-interval 0.01");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const std::regex line(R"(  \.\.\. grow (\d+)%, \d+\.\d s, about \d+\.\d s left)");
  EXPECT_TRUE(std::regex_search(r.output, line)) << r.output;

  r = test::runCommand(test::cookExecutable().string() + " nose --proxy 0.5 --output-dir " + d("json") +
                       " --progress json --progress-interval 0.01 2>/dev/null");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  std::istringstream lines(r.output);
  std::string text;
  int progress = 0, done = 0, finished = 0;
  double lastFraction = -1.0;
  while (std::getline(lines, text)) {
    // Under ThreadSanitizer the runtime's own symbolizer can print a line of
    // its diagnostics on the process's stdout; that is not the cook's output.
    if (text.rfind("LLVMSymbolizer:", 0) == 0) continue;
    json e;
    ASSERT_NO_THROW(e = json::parse(text)) << "every stdout line is one JSON object: " << text;
    const std::string event = e.at("event");
    if (event == "progress" && e["node"] == "grow") {
      ++progress;
      const double f = e["fraction"];
      EXPECT_GE(f, lastFraction) << "the fraction never goes back";
      lastFraction = f;
      EXPECT_GE(e["elapsed"].get<double>(), 0.0);
    }
    if (event == "done") ++done;
    if (event == "finished") {
      ++finished;
      EXPECT_EQ(e["exit_code"], 0);
    }
  }
  EXPECT_GT(progress, 0) << r.output;
  EXPECT_EQ(done, 6) << "one done event per node";
  EXPECT_EQ(finished, 1);

  r = cook(d("graph.json") + " --progress yaml");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("--progress: expected text, json or none"), std::string::npos) << r.output;
}

TEST_F(CookCli, OnATerminalRunningNodesAreDrawnInPlace) {
  if (test::runCommand("command -v script").exitCode != 0) GTEST_SKIP() << "script (bsdutils) is absent";
  const std::string cookLine = test::cookExecutable().string() + " nose --proxy 0.5 --output-dir " + d("out");
  // script(1) gives the cook a pseudo-terminal as stdout.
  const auto tty = test::runCommand("script -qec \"" + cookLine + "\" /dev/null");
  ASSERT_EQ(tty.exitCode, 0) << tty.output;
  EXPECT_NE(tty.output.find("  ... stats running"), std::string::npos) << tty.output;
  EXPECT_NE(tty.output.find("\033[A\r\033[K"), std::string::npos) << "live lines are erased and redrawn";
  EXPECT_NE(tty.output.find("[6/6] stats"), std::string::npos);
  EXPECT_EQ(tty.output.find("\033[A", tty.output.find("cooked ")), std::string::npos) << "nothing is drawn after the summary";
  const auto piped = test::runCommand(cookLine + " --progress-interval 0.05 | cat");
  ASSERT_EQ(piped.exitCode, 0) << piped.output;
  EXPECT_EQ(piped.output.find('\033'), std::string::npos) << "a pipe gets plain lines";
  EXPECT_NE(piped.output.find("  ... "), std::string::npos) << piped.output;
}
