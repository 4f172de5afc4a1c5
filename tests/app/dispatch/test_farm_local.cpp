// skingraph-cook --dispatch local: the farm plan run as background processes.
// The outputs must be those of a plain cook, byte for byte; a killed job is
// reported with its log, and --resume finishes without recomputing what the
// cache holds; a wedge cooks every variant into its own folder.
#include <signal.h>

#include <chrono>
#include <regex>
#include <thread>

#include <gtest/gtest.h>

#include "FarmFixture.h"

using namespace skg;
using namespace skg::test;
namespace fs = std::filesystem;

TEST(LocalDispatch, CooksTheDefaultGraphAsAPlainCookDoes) {
  TempDir dir;
  const auto r = runCommand(cookExecutable().string() + " " + fullFace() + " --dispatch local --proxy " + kFarmProxy + " --output-dir '" +
                            (dir / "out").string() + "' --report '" + (dir / "report.json").string() + "'");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  expectSameFiles(plainFullFaceCook(), dir / "out");
  const auto report = readJson(dir / "report.json");
  EXPECT_EQ(report["dispatch"], "local");
  ASSERT_EQ(report["jobs"].size(), 9u);
  for (const auto& j : report["jobs"]) EXPECT_EQ(j["task_results"][0]["state"], "completed") << j["name"];
  // Each job's own cook report is kept beside its log.
  EXPECT_TRUE(fs::exists(fs::path(jobOf(report, "spline")["task_results"][0]["log"].get<std::string>())));
}

TEST(LocalDispatch, AKilledJobIsReportedAndResumeFinishesWithoutRecomputing) {
  TempDir dir;
  const fs::path log = dir / "dispatch.log";
  const std::vector<std::string> args{fullFace(), "--dispatch", "local", "--proxy", kFarmProxy, "--output-dir", (dir / "out").string(),
                                      "--report", (dir / "report.json").string()};
  const int dispatcher = spawnCook(args, log);
  ASSERT_GT(dispatcher, 0);
  // Kill the spline's cook as soon as it has started.
  const std::regex started("farm: spline started \\(pid ([0-9]+)\\)");
  int victim = 0;
  for (int i = 0; i < 6000 && victim == 0; ++i) {
    std::smatch m;
    const std::string text = readText(log);
    if (std::regex_search(text, m, started)) victim = std::stoi(m[1]);
    else std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_GT(victim, 0) << readText(log);
  ::kill(victim, SIGKILL);
  const int code = waitForExit(dispatcher);
  const std::string out = readText(log);
  EXPECT_EQ(code, 1) << out;
  EXPECT_NE(out.find("farm job spline failed (killed by signal 9); log: "), std::string::npos) << out;
  EXPECT_NE(out.find("run again with --resume"), std::string::npos) << out;
  auto report = readJson(dir / "report.json");
  EXPECT_EQ(jobOf(report, "spline")["task_results"][0]["state"], "failed");
  EXPECT_EQ(jobOf(report, "render")["task_results"][0]["state"], "never ran");
  EXPECT_EQ(jobOf(report, "sinks")["task_results"][0]["state"], "never ran");

  const auto r = runCommand(cookCommand(args) + " --resume");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  report = readJson(dir / "report.json");
  for (const char* done : {"prep", "grow_forehead", "grow_nose", "grow_cheek", "grow_chin"})
    EXPECT_EQ(jobOf(report, done)["state"], "skipped (--resume: the cache holds its results)") << done;
  for (const char* redo : {"spline", "render", "sinks"}) EXPECT_EQ(jobOf(report, redo)["task_results"][0]["state"], "completed") << redo;
  expectSameFiles(plainFullFaceCook(), dir / "out");
}

TEST(LocalDispatch, AWedgeCooksEveryVariantIntoItsOwnFolderSharingTheRest) {
  TempDir dir;
  const auto r = runCommand(cookExecutable().string() + " " + fullFace() + " --dispatch local --local-jobs 2 --proxy " + kFarmProxy +
                            " --wedge grow_nose.seed=8,11 --output-dir '" + (dir / "out").string() + "' --report '" +
                            (dir / "report.json").string() + "'");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  // Seed 8 is the graph's own: that variant is the plain cook.
  expectSameFiles(plainFullFaceCook(), dir / "out" / "grow_nose.seed-8");
  const fs::path other = dir / "out" / "grow_nose.seed-11";
  EXPECT_NE(readText(other / "face_normals.exr"), readText(plainFullFaceCook() / "face_normals.exr")) << "another nose";
  EXPECT_EQ(readText(other / "forehead_normals.exr"), readText(plainFullFaceCook() / "forehead_normals.exr"));
  const auto report = readJson(dir / "report.json");
  ASSERT_EQ(report["jobs"].size(), 2u);
  EXPECT_EQ(report["jobs"][0]["name"], "common");
  EXPECT_EQ(report["jobs"][1]["task_results"].size(), 2u);
  // The variants read the shared growth from the cache: their reports say so.
  const fs::path reports = fs::path(report["jobs"][1]["task_results"][0]["log"].get<std::string>()).parent_path().parent_path() / "reports";
  const auto variant = readJson(reports / "variants-grow_nose.seed-11.json");
  EXPECT_EQ(variant["nodes"]["grow_forehead"]["status"], "cached") << "grown once, by the common job";
  EXPECT_EQ(variant["nodes"]["grow_nose"]["status"], "computed");
  EXPECT_EQ(variant["nodes"]["select_nose"]["status"], "cached");

  auto bad = runCommand(cookExecutable().string() + " " + fullFace() + " --dispatch local --wedge nosuch.seed=1,2 --output-dir '" +
                        (dir / "bad").string() + "'");
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_NE(bad.output.find("--wedge: no node 'nosuch'"), std::string::npos) << bad.output;
  bad = runCommand(cookExecutable().string() + " " + fullFace() + " --wedge grow_nose.seed=1,2");
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_NE(bad.output.find("--wedge needs --dispatch"), std::string::npos) << bad.output;
}
