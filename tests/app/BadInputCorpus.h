#pragma once
// The bad-input corpus (issue #20, docs/reliability.md): generated cases of
// broken graph files, parameters, command lines, images, photo sets and
// meshes, each cooked by the real skingraph-cook. A case passes when the
// cook ends with a clean error: the expected exit code, a message that names
// the culprit, nothing at a final output path, and no process left behind.
#include <filesystem>
#include <string>
#include <vector>

namespace skg::test {

struct BadInputCase {
  std::string name;                  // what is wrong, for the failure message
  std::vector<std::string> args;     // after the executable; the runner adds --output-dir and --quiet
  std::vector<std::string> culprit;  // each must appear in the output (file, JSON pointer, node, flag...)
  int exitCode = 2;                  // 1: a node failed; 2: invalid graph or command line
};

struct CorpusTally {
  int tried = 0, clean = 0, accepted = 0, wrongExit = 0, crashed = 0, hung = 0, unnamed = 0, wrote = 0, leftBehind = 0;
  int leaked = 0;  // LeakSanitizer reports (in the sanitize preset, where the cook is instrumented)
  std::vector<std::string> failures;  // one line per case that was not a clean error
  std::string summary(const std::string& category) const;
};

// Runs every case (two at a time; each gets `timeoutSeconds`) in folders
// under `work`, as a child subreaper so that no grandchild can escape the
// leftover-process check.
CorpusTally runCorpus(const std::vector<BadInputCase>& cases, const std::filesystem::path& work, double timeoutSeconds = 60.0);

// Generators: each writes its files under `dir` and returns its cases.
std::vector<BadInputCase> graphFileCases(const std::filesystem::path& dir);
std::vector<BadInputCase> parameterCases(const std::filesystem::path& dir);  // every parameter of every node type
std::vector<BadInputCase> commandLineCases(const std::filesystem::path& dir);
std::vector<BadInputCase> imageCases(const std::filesystem::path& dir);
std::vector<BadInputCase> photoSetCases(const std::filesystem::path& dir);
std::vector<BadInputCase> meshCases(const std::filesystem::path& dir);

}  // namespace skg::test
