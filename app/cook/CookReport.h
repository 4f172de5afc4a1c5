#pragma once
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "graph_runtime/Evaluator.h"

namespace skg {

// The JSON report of one cook: per node its status ("computed", "cached",
// "error", "cancelled" or "skipped": not needed because what it feeds was
// cached), seconds, cache source, error and files written.
nlohmann::json makeCookReport(const Graph& graph, const std::filesystem::path& graphPath, const CookResult& result,
                              int exitCode, int threads, const MemoryCache::Stats& cacheStats);
std::string reportStatusOf(const NodeStatus& s);

}  // namespace skg
