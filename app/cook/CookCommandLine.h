#pragma once
// skingraph-cook's command line, parsed into plain options.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "graph_runtime/CostLimits.h"

namespace skg {

struct ParamOverride {
  std::string node, param, text;  // from --set NODE.PARAM=TEXT; node empty: an exposed parameter
};

struct CookCommandLine {
  std::filesystem::path graph;
  std::vector<ParamOverride> overrides;
  std::filesystem::path outputDir;
  std::filesystem::path reportPath;
  std::filesystem::path cacheDir;
  int threads = 0;
  double proxy = 1.0;  // --proxy: every resolution parameter scaled (graph_runtime/Proxy.h)
  std::size_t cacheMB = 4096;
  CostLimits limits;  // --max-seconds, --max-memory-gb (graph_runtime/CostLimits.h)
  bool listNodes = false;
  bool listPresets = false;
  bool help = false;
  bool quiet = false;
  bool allowOutsideOutput = false;  // sinks may write outside --output-dir (graph_runtime/OutputPaths.h)
  bool stamp = false;               // output files record date and host (off: identical bytes every run)
};

// Throws std::invalid_argument with a message that names the bad argument.
CookCommandLine parseCookCommandLine(const std::vector<std::string>& args);
std::string cookUsage();

}  // namespace skg
