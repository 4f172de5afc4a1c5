#pragma once
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "CookCommandLine.h"
#include "graph_runtime/Evaluator.h"

namespace skg {

// The JSON report of one cook: per node its status ("computed", "cached",
// "error", "cancelled" or "skipped": not needed because what it feeds was
// cached), seconds, cache source, error and files written.
nlohmann::json makeCookReport(const Graph& graph, const std::filesystem::path& graphPath, const CookResult& result,
                              int exitCode, int threads, const MemoryCache::Stats& cacheStats);
std::string reportStatusOf(const NodeStatus& s);

// Where a report's figures came from, written into every report whatever the
// outcome: the SkinGraph build, the command line, the graph file and a hash of
// its bytes, the overrides applied, the host, the start and end, the threads.
struct CookProvenance {
  std::vector<std::string> args;
  std::filesystem::path graph;        // the file cooked (a preset name resolved)
  std::vector<ParamOverride> overrides;
  int threads = 0;
  std::chrono::system_clock::time_point started = std::chrono::system_clock::now();
};
// The provenance object; "ended" is now.
nlohmann::json provenanceJson(const CookProvenance& p);
// The hex content hash of a graph file's bytes, or null when it cannot be read.
nlohmann::json graphFileHash(const std::filesystem::path& file);

}  // namespace skg
