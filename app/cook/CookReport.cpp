#include "CookReport.h"

namespace skg {

std::string reportStatusOf(const NodeStatus& s) {
  if (s.state == NodeState::Error) return "error";
  if (s.state == NodeState::Dirty) return "cancelled";
  if (s.source == ResultSource::MemoryCache || s.source == ResultSource::DiskCache) return "cached";
  return "computed";
}

nlohmann::json makeCookReport(const Graph& graph, const std::filesystem::path& graphPath, const CookResult& result,
                              int exitCode, int threads, const MemoryCache::Stats& cacheStats) {
  using nlohmann::json;
  json nodes = json::object();
  json files = json::array();
  for (const auto& [id, n] : graph.nodes()) {
    json entry = {{"type", n.type->name}};
    auto it = result.nodes.find(id);
    if (it == result.nodes.end()) {
      entry["status"] = "skipped";
      entry["cache"] = nullptr;
    } else {
      const NodeStatus& s = it->second;
      entry["status"] = reportStatusOf(s);
      entry["cache"] = s.source == ResultSource::MemoryCache ? json("memory")
                       : s.source == ResultSource::DiskCache ? json("disk")
                                                              : json(nullptr);
      entry["seconds"] = s.seconds;
      entry["hash"] = s.hash.hex();
      if (!s.message.empty()) entry["error"] = s.message;
      if (!s.filesWritten.empty()) entry["files"] = s.filesWritten;
      if (!s.report.is_null()) entry["report"] = s.report;
      for (const auto& f : s.filesWritten) files.push_back(f);
    }
    nodes[id] = entry;
  }
  return {{"graph", graphPath.string()},
          {"ok", result.ok},
          {"exit_code", exitCode},
          {"seconds", result.seconds},
          {"threads", threads},
          {"computed", result.computed},
          {"cached", result.fromCache},
          {"files", files},
          {"memory_cache", {{"entries", cacheStats.entries}, {"bytes", cacheStats.bytes}, {"budget", cacheStats.budget}}},
          {"nodes", nodes}};
}

}  // namespace skg
