#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace skg::test {

// ../shared/data from the project root; empty when absent (tests then GTEST_SKIP).
std::filesystem::path sharedData();
std::filesystem::path fixtures();
std::filesystem::path presets();
std::filesystem::path cookExecutable();

// A fresh empty folder under the system temp dir, removed when destroyed.
class TempDir {
public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

private:
  std::filesystem::path path_;
};

struct CommandResult {
  int exitCode = -1;
  std::string output;  // stdout and stderr together
};
// Runs a shell command line, capturing its output.
CommandResult runCommand(const std::string& commandLine);
// Starts skingraph-cook with `args` (no shell), stdout and stderr into `log`;
// the child's PID, or -1 when it could not be started.
int spawnCook(const std::vector<std::string>& args, const std::filesystem::path& log);
std::string readText(const std::filesystem::path& path);  // the file's bytes ("" when it cannot be read)
void writeBytes(const std::filesystem::path& path, const std::string& bytes);
void writeBytes(const std::filesystem::path& path, const std::vector<unsigned char>& bytes);

}  // namespace skg::test

// Skips the current test with a clear message when the shared data is absent.
#define SKG_REQUIRE_SHARED_DATA(sub)                                                                   \
  do {                                                                                                 \
    if (skg::test::sharedData().empty() || !std::filesystem::exists(skg::test::sharedData() / (sub)))  \
      GTEST_SKIP() << "shared test data not found (" << (sub) << "): ../shared/data is absent";        \
  } while (0)
