#include "CookInputs.h"

#include <fstream>
#include <sstream>

#include "graph_runtime/JsonText.h"

namespace skg {
namespace {

constexpr std::uintmax_t kMaxParamsFileBytes = 1u << 20;

// The spec an override sets: the node's parameter, or an exposed
// parameter's first target (all its targets share one type). Null when there
// is none; applying the override then gives the precise error.
const ParamSpec* specOf(const Graph& graph, const PresetInfo& preset, const ParamOverride& o) {
  if (!o.node.empty()) return graph.hasNode(o.node) ? graph.node(o.node).type->findParam(o.param) : nullptr;
  for (const ExposedParam& e : preset.exposed)
    if (e.name == o.param && !e.targets.empty() && graph.hasNode(e.targets.front().first))
      return graph.node(e.targets.front().first).type->findParam(e.targets.front().second);
  return nullptr;
}

// "--set NODE.PARAM", or "--params FILE /NODE.PARAM" (the file's JSON pointer names the key).
std::string label(const ParamOverride& o) {
  return o.from == "--set" ? o.from + " " + (o.node.empty() ? o.param : o.node + "." + o.param) : o.from;
}

}  // namespace

std::filesystem::path resolveGraphArgument(const std::filesystem::path& arg, const std::filesystem::path& shippedPresets,
                                           std::ostream& err) {
  std::error_code ec;
  if (std::filesystem::exists(arg, ec)) return arg;
  const bool bareName = !arg.has_parent_path() && (arg.extension().empty() || arg.extension() == ".json");
  if (!bareName) return arg;  // loadGraph says what is wrong with the path
  const std::string name = arg.stem().string();
  for (const PresetEntry& p : findPresets(presetSearchPath(shippedPresets))) {
    if (p.name != name) continue;
    for (const auto& other : p.shadowing)
      err << "skingraph-cook: preset '" << name << "' is " << p.path.string() << "; " << other.string()
          << " has the same name and is not used (the first on the search path wins)\n";
    return p.path;
  }
  throw GraphError(arg.string() + ": no such file, and no preset of that name on the search path "
                   "(SKINGRAPH_PRESET_PATH, then the shipped presets; see --list-presets)");
}

std::vector<ParamOverride> readParamsFile(const std::filesystem::path& file) {
  const std::string source = "--params " + file.string();
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (ec || !std::filesystem::exists(status)) throw GraphError(source + ": no such file");
  if (!std::filesystem::is_regular_file(status)) throw GraphError(source + ": not a regular file (a folder, device, FIFO or socket)");
  if (std::filesystem::file_size(file, ec) > kMaxParamsFileBytes)
    throw GraphError(source + ": larger than 1 MiB; a params file is a small JSON object");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw GraphError(source + ": cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  const nlohmann::json doc = parseJsonDocument(text.str(), source);
  if (!doc.is_object()) throw GraphError(source + ": expected a JSON object of {\"NODE.PARAM\": value}, got " + jsonForMessage(doc, 60));
  std::vector<ParamOverride> out;
  for (const auto& [key, value] : doc.items()) {
    const std::string pointer = "/" + escapeInvalidUtf8(key);
    const auto dot = key.find('.');
    if (key.empty() || dot == 0 || (dot != std::string::npos && dot + 1 == key.size()))
      throw GraphError(source + ": " + pointer + ": expected NODE.PARAM or an exposed NAME as the key");
    if (value.is_null()) throw GraphError(source + ": " + pointer + ": null is not a value");
    ParamOverride o;
    if (dot == std::string::npos) o.param = key;
    else {
      o.node = key.substr(0, dot);
      o.param = key.substr(dot + 1);
    }
    o.text = value.is_string() ? value.get<std::string>() : value.dump();
    o.from = source + " " + pointer;
    out.push_back(std::move(o));
  }
  return out;
}

void applyOverrides(Graph& graph, const PresetInfo& preset, std::vector<ParamOverride>& overrides) {
  for (ParamOverride& o : overrides) {
    // Inputs only: a Write path is relative to --output-dir, inside its sandbox.
    if (const ParamSpec* spec = specOf(graph, preset, o);
        spec && spec->type == ParamType::FilePath && spec->fileRole != FileRole::Write && !o.text.empty()) {
      const std::filesystem::path given(o.text);
      if (given.is_relative()) o.text = std::filesystem::absolute(given).lexically_normal().string();
    }
    if (o.node.empty()) {
      try {
        setExposed(graph, preset, o.param, o.text);
      } catch (const ParamError& e) {
        throw GraphError(label(o) + ": " + e.what());
      }
      continue;
    }
    if (!graph.hasNode(o.node)) throw GraphError(label(o) + ": no node '" + o.node + "' in the graph");
    try {
      graph.setParamText(o.node, o.param, o.text);
    } catch (const GraphError& e) {
      throw GraphError(label(o) + ": " + e.what());
    }
  }
}

}  // namespace skg
