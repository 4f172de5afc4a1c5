#pragma once
// What the farm-cook tests share: a plain local cook of the default graph at
// proxy size to compare with, byte for byte, and reading a dispatch report.
#include <sys/wait.h>

#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/TestPaths.h"

namespace skg::test {

inline constexpr const char* kFarmProxy = "0.25";

// Every file of `reference` (not recursive) is in `other` with the same bytes.
inline void expectSameFiles(const std::filesystem::path& reference, const std::filesystem::path& other) {
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(reference)) {
    if (!e.is_regular_file()) continue;
    ++files;
    EXPECT_EQ(readText(e.path()), readText(other / e.path().filename())) << e.path().filename() << " differs from the local cook";
  }
  EXPECT_GE(files, 20) << "the default graph writes twenty files";
}

inline std::string fullFace() { return std::string(SKINGRAPH_PRESETS) + "/full_face.json"; }

// The plain local cook, once per test program.
inline const std::filesystem::path& plainFullFaceCook() {
  static TempDir dir;
  static const bool cooked = [] {
    const auto r = runCommand(cookExecutable().string() + " " + fullFace() + " --quiet --proxy " + kFarmProxy + " --output-dir '" +
                              (dir / "out").string() + "'");
    EXPECT_EQ(r.exitCode, 0) << r.output;
    return true;
  }();
  (void)cooked;
  static const std::filesystem::path out = dir / "out";
  return out;
}

inline nlohmann::json readJson(const std::filesystem::path& p) { return nlohmann::json::parse(readText(p)); }

// The exit code of a spawned cook (spawnCook), once it has ended; -1 when it was killed.
inline int waitForExit(int pid) {
  int status = 0;
  if (::waitpid(pid, &status, 0) != pid || !WIFEXITED(status)) return -1;
  return WEXITSTATUS(status);
}

// The cook's command line for runCommand, each argument quoted.
inline std::string cookCommand(const std::vector<std::string>& args) {
  std::string line = cookExecutable().string();
  for (const std::string& a : args) line += " '" + a + "'";
  return line;
}

// The job entry named `name` in a dispatch report.
inline nlohmann::json jobOf(const nlohmann::json& report, const std::string& name) {
  for (const auto& j : report["jobs"])
    if (j["name"] == name) return j;
  return nullptr;
}

}  // namespace skg::test
