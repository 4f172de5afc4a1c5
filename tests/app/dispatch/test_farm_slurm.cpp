// skingraph-cook --dispatch slurm on a real one-node Slurm cluster started on
// this machine (scripts/slurm-local.sh: slurmctld, slurmd and munged on
// localhost with a generated slurm.conf). Skipped where slurm-wlm or munge
// is not installed. The outputs must be a plain cook's, byte for byte.
#include <signal.h>

#include <chrono>
#include <cstdlib>
#include <thread>

#include <gtest/gtest.h>

#include "FarmFixture.h"

using namespace skg;
using namespace skg::test;
namespace fs = std::filesystem;

namespace {

class SlurmCluster : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    const auto r = runCommand("bash '" SKINGRAPH_SOURCE_DIR "/scripts/slurm-local.sh' start '" + (*dir_ / "cluster").string() + "'");
    if (r.exitCode == 77) {
      skip_ = "slurm-wlm or munge is not installed: " + r.output;
      return;
    }
    ASSERT_EQ(r.exitCode, 0) << r.output;
    ::setenv("SLURM_CONF", (*dir_ / "cluster" / "slurm.conf").c_str(), 1);
  }
  static void TearDownTestSuite() {
    runCommand("bash '" SKINGRAPH_SOURCE_DIR "/scripts/slurm-local.sh' stop '" + (*dir_ / "cluster").string() + "'");
    ::unsetenv("SLURM_CONF");
    delete dir_;
    dir_ = nullptr;
  }
  void SetUp() override {
    if (!skip_.empty()) GTEST_SKIP() << skip_;
  }
  std::string cook(const TempDir& dir, const std::string& extra) {
    return cookExecutable().string() + " " + fullFace() + " --dispatch slurm --proxy " + kFarmProxy + " --output-dir '" +
           (dir / "out").string() + "' --report '" + (dir / "report.json").string() + "' " + extra;
  }
  static TempDir* dir_;
  static std::string skip_;
};

TempDir* SlurmCluster::dir_ = nullptr;
std::string SlurmCluster::skip_;

}  // namespace

TEST_F(SlurmCluster, TheDefaultGraphCooksAsJobsWithDependenciesAndMatchesALocalCook) {
  TempDir dir;
  const auto r = runCommand(cook(dir, ""));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  expectSameFiles(plainFullFaceCook(), dir / "out");
  const auto report = readJson(dir / "report.json");
  EXPECT_EQ(report["dispatch"], "slurm");
  ASSERT_EQ(report["jobs"].size(), 9u);
  std::set<std::string> ids;
  for (const auto& j : report["jobs"]) {
    EXPECT_EQ(j["task_results"][0]["state"], "completed") << j["name"];
    ids.insert(j["id"].get<std::string>());
  }
  EXPECT_EQ(ids.size(), 9u) << "one Slurm job each";
  EXPECT_NE(r.output.find("submitted spline as Slurm job"), std::string::npos) << r.output;
  // Slurm was told the order: the spline waited for the four grows.
  const auto spline = jobOf(report, "spline");
  EXPECT_EQ(spline["after"].size(), 5u);
  EXPECT_NE(r.output.find(", after:" + jobOf(report, "prep")["id"].get<std::string>() + ":"), std::string::npos) << r.output;
}

TEST_F(SlurmCluster, AWedgeOfFourSeedsIsAJobArray) {
  TempDir dir;
  const auto r = runCommand(cook(dir, "--wedge grow_nose.seed=8,11,12,13"));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("(array of 4)"), std::string::npos) << r.output;
  expectSameFiles(plainFullFaceCook(), dir / "out" / "grow_nose.seed-8");
  std::set<std::string> faces;
  for (const char* seed : {"8", "11", "12", "13"}) {
    const fs::path v = dir / "out" / (std::string("grow_nose.seed-") + seed);
    faces.insert(readText(v / "face_normals.exr"));
    EXPECT_EQ(readText(v / "cheek_normals.exr"), readText(plainFullFaceCook() / "cheek_normals.exr")) << seed;
  }
  EXPECT_EQ(faces.size(), 4u) << "four different noses";
  const auto report = readJson(dir / "report.json");
  ASSERT_EQ(report["jobs"].size(), 2u);
  EXPECT_EQ(report["jobs"][1]["task_results"].size(), 4u);
}

TEST_F(SlurmCluster, AJobKilledMidWayIsReportedAndResumeCompletesTheCook) {
  TempDir dir;
  const fs::path log = dir / "dispatch.log";
  const std::vector<std::string> args{fullFace(), "--dispatch", "slurm", "--proxy", kFarmProxy, "--output-dir", (dir / "out").string(),
                                      "--report", (dir / "report.json").string()};
  const int dispatcher = spawnCook(args, log);
  ASSERT_GT(dispatcher, 0);
  // scancel the spline's job once Slurm runs it.
  std::string victim;
  for (int i = 0; i < 6000 && victim.empty(); ++i) {
    const auto q = runCommand("squeue -h -n skg-spline -t RUNNING -o %i");
    if (q.exitCode == 0 && !q.output.empty()) victim = q.output.substr(0, q.output.find('\n'));
    else std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_FALSE(victim.empty()) << readText(log);
  runCommand("scancel " + victim);
  const int code = waitForExit(dispatcher);
  const std::string out = readText(log);
  EXPECT_EQ(code, 1) << out;
  EXPECT_NE(out.find("farm job spline cancelled"), std::string::npos) << out;
  auto report = readJson(dir / "report.json");
  EXPECT_EQ(jobOf(report, "sinks")["task_results"][0]["state"], "never ran") << out;
  EXPECT_TRUE(runCommand("squeue -h -n skg-sinks -o %i").output.empty()) << "the dependents are not left pending";

  const auto r = runCommand(cookCommand(args) + " --resume");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  report = readJson(dir / "report.json");
  for (const char* done : {"prep", "grow_forehead", "grow_nose", "grow_cheek", "grow_chin"})
    EXPECT_EQ(jobOf(report, done)["state"], "skipped (--resume: the cache holds its results)") << done;
  expectSameFiles(plainFullFaceCook(), dir / "out");
}
