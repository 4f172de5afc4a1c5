#include "Preset.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "Errors.h"

namespace skg {

PresetInfo presetInfo(const Graph& graph, const std::string& source) {
  PresetInfo info;
  const nlohmann::json& md = graph.metadata;
  if (md.contains("exposed")) {
    if (!md["exposed"].is_array()) throw GraphError(source + ": metadata.exposed must be an array");
    for (std::size_t i = 0; i < md["exposed"].size(); ++i) {
      const auto& e = md["exposed"][i];
      const std::string where = source + ": exposed parameter " + std::to_string(i);
      if (!e.is_object() || !e.contains("name") || !e["name"].is_string() || !e.contains("targets") || !e["targets"].is_array() ||
          e["targets"].empty())
        throw GraphError(where + ": needs \"name\" and a non-empty \"targets\" list of NODE.PARAM");
      ExposedParam p;
      p.name = e["name"].get<std::string>();
      const std::string at = " (/metadata/exposed/" + std::to_string(i);
      for (const char* text : {"doc", "label"}) {
        if (!e.contains(text)) continue;
        if (!e[text].is_string()) throw GraphError(where + at + "/" + text + "): \"" + text + "\" must be a string, not " + e[text].dump());
        (std::string(text) == "doc" ? p.doc : p.label) = e[text].get<std::string>();
      }
      for (const char* bound : {"min", "max"}) {
        if (!e.contains(bound)) continue;
        if (!e[bound].is_number() || !std::isfinite(e[bound].get<double>()))
          throw GraphError(where + at + "/" + bound + "): \"" + bound + "\" must be a finite number, not " + e[bound].dump());
        (std::string(bound) == "min" ? p.min : p.max) = e[bound].get<double>();
      }
      std::optional<ParamType> type;
      for (std::size_t k = 0; k < e["targets"].size(); ++k) {
        const auto& t = e["targets"][k];
        if (!t.is_string())
          throw GraphError(where + at + "/targets/" + std::to_string(k) + "): a target is a \"NODE.PARAM\" string, not " + t.dump());
        auto [node, param] = splitEndpoint(t.get<std::string>());
        if (!graph.hasNode(node)) throw GraphError(where + " ('" + p.name + "'): no node '" + node + "'");
        const ParamSpec* spec = graph.node(node).type->findParam(param);
        if (!spec) throw GraphError(where + " ('" + p.name + "'): node '" + node + "' has no parameter '" + param + "'");
        if (type && *type != spec->type) throw GraphError(where + " ('" + p.name + "'): its targets have different types");
        type = spec->type;
        p.targets.emplace_back(node, param);
      }
      info.exposed.push_back(std::move(p));
    }
  }
  if (md.contains("outputs")) {
    if (!md["outputs"].is_array()) throw GraphError(source + ": metadata.outputs must be an array");
    for (std::size_t k = 0; k < md["outputs"].size(); ++k) {
      const auto& o = md["outputs"][k];
      if (!o.is_object() || !o.contains("name") || !o.contains("from") || !o["name"].is_string() || !o["from"].is_string())
        throw GraphError(source + ": output " + std::to_string(k) + " (/metadata/outputs/" + std::to_string(k) +
                         "): needs string fields \"name\" and \"from\" (NODE.PORT)");
      auto [node, port] = splitEndpoint(o["from"].get<std::string>());
      if (!graph.hasNode(node) || !graph.node(node).type->findOutput(port))
        throw GraphError(source + ": output '" + o["name"].get<std::string>() + "': no port '" + node + "." + port + "'");
      info.outputs.push_back({o["name"].get<std::string>(), node, port});
    }
  }
  if (md.contains("inputs")) {
    if (!md["inputs"].is_array()) throw GraphError(source + ": metadata.inputs must be an array");
    for (std::size_t k = 0; k < md["inputs"].size(); ++k) {
      const auto& i = md["inputs"][k];
      if (!i.is_object() || !i.contains("name") || !i.contains("to") || !i["name"].is_string() || !i["to"].is_string())
        throw GraphError(source + ": input " + std::to_string(k) + " (/metadata/inputs/" + std::to_string(k) +
                         "): needs string fields \"name\" and \"to\" (NODE.PORT)");
      auto [node, port] = splitEndpoint(i["to"].get<std::string>());
      if (!graph.hasNode(node) || !graph.node(node).type->findInput(port))
        throw GraphError(source + ": input '" + i["name"].get<std::string>() + "': no port '" + node + "." + port + "'");
      info.inputs.push_back({i["name"].get<std::string>(), node, port});
    }
  }
  return info;
}

void setExposed(Graph& graph, const PresetInfo& info, const std::string& name, const std::string& text) {
  const auto it = std::find_if(info.exposed.begin(), info.exposed.end(), [&](const ExposedParam& p) { return p.name == name; });
  if (it == info.exposed.end()) {
    std::string known;
    for (const auto& p : info.exposed) known += (known.empty() ? "" : ", ") + p.name;
    throw ParamError("no exposed parameter '" + name + "'" + (known.empty() ? std::string(" (this graph exposes none)") : " (it exposes: " + known + ")"));
  }
  for (const auto& [node, param] : it->targets) {
    ParamSpec spec = *graph.node(node).type->findParam(param);
    if (it->min) spec.min = spec.min ? std::max(*spec.min, *it->min) : *it->min;
    if (it->max) spec.max = spec.max ? std::min(*spec.max, *it->max) : *it->max;
    ParamValue v;
    try {
      v = paramFromText(spec, text);
    } catch (const ParamError& e) {
      throw ParamError("exposed parameter '" + name + "': " + e.what());
    }
    graph.setParam(node, param, v);
  }
}

std::map<std::string, std::string> insertPreset(Graph& graph, const Graph& preset, const PresetInfo& info, const std::string& prefix) {
  auto id = [&](const std::string& n) { return prefix + "_" + n; };
  for (const auto& [nid, n] : preset.nodes()) {
    graph.addNodeLike(n, id(nid));
    for (const auto& [pname, value] : n.params.values()) graph.setParam(id(nid), pname, value);
    graph.setUi(id(nid), n.ui);
  }
  for (const auto& [nid, n] : preset.nodes())
    for (const Link& l : n.inputs) graph.connect(id(l.fromNode), l.fromPort, id(l.toNode), l.toPort, l.key);
  std::map<std::string, std::string> outputs;
  for (const auto& o : info.outputs) outputs[o.name] = id(o.node) + "." + o.port;
  for (const auto& i : info.inputs) outputs[i.name] = id(i.node) + "." + i.port;
  return outputs;
}

std::vector<std::filesystem::path> presetSearchPath(const std::filesystem::path& installDir) {
  // A studio's folders come first, so that a preset of theirs overrides a
  // shipped one of the same name (which findPresets reports as shadowed).
  std::vector<std::filesystem::path> path;
  if (const char* env = std::getenv("SKINGRAPH_PRESET_PATH"); env && *env) {
    std::stringstream ss(env);
    std::string dir;
    while (std::getline(ss, dir, ':'))
      if (!dir.empty()) path.emplace_back(dir);
  }
  path.push_back(installDir);
  return path;
}

std::vector<PresetEntry> findPresets(const std::vector<std::filesystem::path>& searchPath) {
  std::vector<PresetEntry> found;
  for (const auto& dir : searchPath) {
    std::vector<std::filesystem::path> files;
    for (const auto& sub : {dir, dir / "regions"}) {
      std::error_code ec;
      for (const auto& e : std::filesystem::directory_iterator(sub, ec))
        if (e.is_regular_file() && e.path().extension() == ".json") files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      const std::string name = f.stem().string();
      auto it = std::find_if(found.begin(), found.end(), [&](const PresetEntry& p) { return p.name == name; });
      if (it != found.end()) it->shadowing.push_back(f);
      else found.push_back({name, f, {}});
    }
  }
  return found;
}

}  // namespace skg
