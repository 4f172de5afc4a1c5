#include "CookReport.h"

#include "graph_runtime/GraphInstance.h"

#include <ctime>
#include <fstream>
#include <iterator>

#include "graph_runtime/AtomicFile.h"
#include "graph_runtime/GraphFile.h"
#include "graph_runtime/Hash.h"
#include "graph_runtime/Version.h"

namespace skg {
namespace {

// ISO 8601 in UTC with milliseconds: 2026-12-15T14:23:40.123Z.
std::string isoUtc(std::chrono::system_clock::time_point t) {
  const std::time_t seconds = std::chrono::system_clock::to_time_t(t);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char buf[40];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &utc);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(t.time_since_epoch()).count() % 1000;
  char out[48];
  std::snprintf(out, sizeof out, "%s.%03dZ", buf, static_cast<int>(ms));
  return out;
}

}  // namespace

nlohmann::json graphFileHash(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec) || std::filesystem::file_size(file, ec) > kMaxGraphFileBytes) return nullptr;
  std::ifstream in(file, std::ios::binary);
  if (!in) return nullptr;
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Hasher h;
  h.append(std::string_view(bytes));
  return h.finish().hex();
}

nlohmann::json provenanceJson(const CookProvenance& p) {
  nlohmann::json overrides = nlohmann::json::array();
  for (const ParamOverride& o : p.overrides)
    overrides.push_back({{"node", o.node.empty() ? nlohmann::json(nullptr) : nlohmann::json(o.node)},
                         {"param", o.param},
                         {"value", o.text},
                         {"from", o.from}});
  return {{"skingraph", {{"version", std::string(skingraphVersion())}, {"git", std::string(skingraphGitDescribe())}}},
          {"command_line", p.args},
          {"graph", p.graph.string()},
          {"graph_hash", graphFileHash(p.graph)},
          {"overrides", overrides},
          {"host", hostName()},
          {"started", isoUtc(p.started)},
          {"ended", isoUtc(std::chrono::system_clock::now())},
          {"threads", p.threads}};
}

std::string reportStatusOf(const NodeStatus& s) {
  if (s.state == NodeState::Error) return "error";
  if (s.state == NodeState::Dirty) return "cancelled";
  if (s.source == ResultSource::MemoryCache || s.source == ResultSource::DiskCache) return "cached";
  if (s.source == ResultSource::UpToDate) return "up-to-date";
  return "computed";
}

nlohmann::json makeCookReport(const Graph& graph, const std::filesystem::path& graphPath, const CookResult& result,
                              int exitCode, int threads, const MemoryCache::Stats& cacheStats) {
  using nlohmann::json;
  json nodes = json::object();
  json files = json::array();
  // The graph's nodes, then the inner nodes of graph instances the cook visited ("nose1/grow").
  std::vector<std::pair<std::string, const GraphNode*>> listed;
  for (const auto& [id, n] : graph.nodes()) listed.emplace_back(id, &n);
  for (const auto& [id, s] : result.nodes)
    if (id.find('/') != std::string::npos)
      if (const GraphNode* inner = findNodeDeep(graph, id)) listed.emplace_back(id, inner);
  for (const auto& [id, n] : listed) {
    json entry = {{"type", n->type->name}};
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
          {"up_to_date", result.upToDate},
          {"files", files},
          {"memory_cache", {{"entries", cacheStats.entries}, {"bytes", cacheStats.bytes}, {"budget", cacheStats.budget}}},
          {"nodes", nodes}};
}

}  // namespace skg
