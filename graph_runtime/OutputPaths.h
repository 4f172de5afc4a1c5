#pragma once
// Where a cook may write: the output sandbox.
//
// Graph files and presets are shared between artists and studios, so what a
// graph says about where its sinks write is not trusted. Every Write path
// parameter resolves against one output root (skingraph-cook's --output-dir,
// else the working folder) and must stay inside it: an absolute path, or a
// relative one whose ".." leave the root, is refused unless the user (never
// the graph) allows writing outside (--allow-outside-output). The path is
// cleaned lexically before use and the cleaned path is what gets written, so
// "a/../b" writes root/b and no ".." reaches the kernel. Links the user placed
// inside the root are followed (AtomicFile writes a link's target); a graph
// cannot create links.
//
// Before a cook, outputPathProblems() also refuses two Write parameters that
// name the same final file (two SaveImage nodes with one path would race on
// it), naming both.

#include <filesystem>
#include <set>
#include <string>
#include <vector>

namespace skg {

class Graph;

struct OutputPolicy {
  std::filesystem::path root;   // empty: the working folder at the time of resolution
  bool allowOutside = false;
  bool stamp = false;           // writers may record date and host in files (off by default: identical bytes)
};

// The absolute, lexically clean path a Write parameter names. Throws
// std::runtime_error naming the value and the root when it leaves the root.
std::filesystem::path resolveSandboxedOutput(const OutputPolicy& policy, const std::string& value);

// One line per problem: "node 'a' parameter 'path': ..." for paths that leave
// the root, and "nodes 'a' and 'b' both write /x/y.png" for clashes.
std::vector<std::string> outputPathProblems(const Graph& graph, const std::set<std::string>& nodes, const OutputPolicy& policy);

}  // namespace skg
