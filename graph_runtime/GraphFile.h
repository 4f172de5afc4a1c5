#pragma once
// Graph files: versioned JSON (docs/graph-format.md), read through a chained
// upgrader and written atomically.
//
// Upgrading happens at two levels, in the manner of MaterialX's
// upgradeVersion(): the document is first brought to the current format
// version one step at a time (v1 -> v2 -> ...), then each node's parameters are
// brought to its type's current version by that type's ParamUpgrader.

#include <cstdint>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "AtomicFile.h"
#include "Graph.h"

namespace skg {

inline constexpr int kGraphFormatVersion = 3;
// A graph file larger than this is refused before it is read (the default
// full-face graph is 20 KB; a 100,000-node graph about 10 MB).
inline constexpr std::uintmax_t kMaxGraphFileBytes = 64u << 20;
// Graph size limits, checked before any node is built: a 200,000-node chain
// plans and cooks in seconds (docs/reliability.md); beyond is not a look-dev graph.
inline constexpr std::size_t kMaxGraphNodes = 200000;
inline constexpr std::size_t kMaxGraphLinks = 1000000;

// Throws GraphError whose message starts with `source` (usually the file path).
nlohmann::json upgradeGraphDocument(nlohmann::json doc, const std::string& source);
Graph graphFromJson(const nlohmann::json& doc, const NodeRegistry& registry, const std::string& source);
nlohmann::json graphToJson(const Graph& graph);

// Reads, upgrades and validates a graph file; sets graph.baseDir to its folder.
Graph loadGraph(const std::filesystem::path& path, const NodeRegistry& registry);
// Writes through an AtomicFile (AtomicFile.h): a crash at any point leaves
// either the old or the new file; links, mode and owner are kept. Throws
// GraphError naming the file.
void saveGraph(const Graph& graph, const std::filesystem::path& path);

}  // namespace skg
