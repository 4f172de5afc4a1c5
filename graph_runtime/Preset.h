#pragma once
// Presets: graph files that expose a few named parameters and outputs, so a
// studio can share a tuned graph (one per face region, say), cook it with
// `--set pore_scale=1.2`, or insert it into another graph as a group.
//
// A preset is an ordinary graph file whose "metadata" carries
//   "exposed": [{"name": "pore_scale", "targets": ["mold.scale"], "doc": "...",
//                "label": "Pore scale", "min": 0.5, "max": 2.0}],   // default: the target's value; range: within the target's
//   "outputs": [{"name": "normals", "from": "grow.normals"}],
//   "inputs":  [{"name": "photos", "to": "ps.photos"}]   // optional: where a host graph plugs in
// Presets are found on a search path: the install's presets/ folder, then the
// folders of SKINGRAPH_PRESET_PATH (colon-separated). Two presets with one
// name are reported, never shadowed silently.

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "Graph.h"

namespace skg {

struct ExposedParam {
  std::string name;
  std::vector<std::pair<std::string, std::string>> targets;  // (node, param), all of one type
  std::string doc;
  std::string label;               // what the editor shows (default: the name)
  std::optional<double> min, max;  // narrower than the target's range, optional
};

struct PresetOutput {
  std::string name;
  std::string node, port;
};

struct PresetInput {
  std::string name;
  std::string node, port;
};

struct PresetInfo {
  std::vector<ExposedParam> exposed;
  std::vector<PresetOutput> outputs;
  std::vector<PresetInput> inputs;
};

// Reads and checks metadata.exposed / metadata.outputs against the graph:
// every target must exist. Throws GraphError naming the preset and entry.
PresetInfo presetInfo(const Graph& graph, const std::string& source);

// Sets an exposed parameter on every target, from command-line text. Throws
// ParamError for an unknown name (listing the known ones) or a bad value.
void setExposed(Graph& graph, const PresetInfo& info, const std::string& name, const std::string& text);

// Adds the preset's nodes to `graph` with ids prefixed "prefix_", and returns
// where its named outputs and inputs now are (name -> "node.port"; an input
// and an output may not share a name).
std::map<std::string, std::string> insertPreset(Graph& graph, const Graph& preset, const PresetInfo& info, const std::string& prefix);

struct PresetEntry {
  std::string name;                   // file stem, e.g. "nose"
  std::filesystem::path path;
  std::vector<std::filesystem::path> shadowing;  // other files with the same name, later on the path
};

// The search path: SKINGRAPH_PRESET_PATH's folders (a studio's), then
// `installDir` (the shipped presets); the first file of a name wins. Presets
// are *.json files directly inside a folder or its regions/ subfolder.
std::vector<std::filesystem::path> presetSearchPath(const std::filesystem::path& installDir);
std::vector<PresetEntry> findPresets(const std::vector<std::filesystem::path>& searchPath);

}  // namespace skg
