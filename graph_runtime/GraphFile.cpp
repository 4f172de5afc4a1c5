#include "GraphFile.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "Errors.h"
#include "GraphInstance.h"
#include "JsonText.h"

namespace skg {
namespace {

using nlohmann::json;

// Format history (docs/graph-format.md):
//   v1  nodes {id, type, params, ui}; links {from, to}.
//   v2  nodes record "type_version", the version of their type their params
//       were written for, so node types can upgrade their own parameters.
//       Links into multi-inputs may carry "key".
//   v3  a node may be a graph instance (GraphInstance.h): "instance" {preset,
//       revision, source_hash, graph} in place of "type"; nothing older changes.
void upgradeV1toV2(json& doc) {
  for (json& n : doc["nodes"])
    if (n.is_object() && !n.contains("type_version")) n["type_version"] = 1;
}
void upgradeV2toV3(json&) {}

const std::vector<std::function<void(json&)>>& upgraders() {
  // upgraders()[v - 1] takes a document from version v to v + 1.
  static const std::vector<std::function<void(json&)>> chain{upgradeV1toV2, upgradeV2toV3};
  static_assert(kGraphFormatVersion == 3, "add an upgrader for the new format version");
  return chain;
}

std::string errnoText() { return std::strerror(errno); }

// "NODE.PORT" names an input its node's type has retired (NodeTypeInfo::retiredInputs).
bool linksRetiredInput(const Graph& g, const std::string& to) {
  const std::size_t dot = to.rfind('.');
  if (dot == std::string::npos) return false;
  const auto it = g.nodes().find(to.substr(0, dot));
  if (it == g.nodes().end() || !it->second.type) return false;
  const auto& retired = it->second.type->retiredInputs;
  return std::find(retired.begin(), retired.end(), to.substr(dot + 1)) != retired.end();
}

// A version number exactly as written: an integer (never a float or a string)
// of at least `lo`. Any integer above `hi` returns hi + 1, "newer than this
// program", so 4294967298 is never read as 2 by wrapping.
int exactVersion(const json& v, int lo, int hi, const std::string& what) {
  if (!v.is_number_integer()) throw GraphError(what + " must be an integer, not " + v.dump());
  if (v.is_number_unsigned() ? v.get<std::uint64_t>() > static_cast<std::uint64_t>(hi) : v.get<std::int64_t>() > hi) return hi + 1;
  const std::int64_t x = v.get<std::int64_t>();
  if (x < lo) throw GraphError(what + " is " + v.dump() + "; versions start at " + std::to_string(lo));
  return static_cast<int>(x);
}

}  // namespace

json upgradeGraphDocument(json doc, const std::string& source) {
  if (!doc.is_object()) throw GraphError(source + ": a graph file holds a JSON object");
  if (!doc.contains("format") || !doc["format"].is_string() || doc["format"].get_ref<const std::string&>() != "skingraph")
    throw GraphError(source + ": not a SkinGraph graph (\"format\" must be \"skingraph\")");
  if (!doc.contains("version")) throw GraphError(source + ": \"version\" is missing");
  const int version = exactVersion(doc["version"], 1, kGraphFormatVersion, source + ": \"version\"");
  if (version > kGraphFormatVersion)
    throw GraphError(source + ": written by a newer SkinGraph (format version " + doc["version"].dump() +
                     "); this program reads versions up to " + std::to_string(kGraphFormatVersion) + ": update SkinGraph");
  if (!doc.contains("nodes") || !doc["nodes"].is_array()) throw GraphError(source + ": \"nodes\" must be an array");
  if (doc.contains("links") && !doc["links"].is_array()) throw GraphError(source + ": \"links\" must be an array");
  if (doc["nodes"].size() > kMaxGraphNodes)
    throw GraphError(source + ": " + std::to_string(doc["nodes"].size()) + " nodes, over the limit of " + std::to_string(kMaxGraphNodes));
  if (doc.contains("links") && doc["links"].size() > kMaxGraphLinks)
    throw GraphError(source + ": " + std::to_string(doc["links"].size()) + " links, over the limit of " + std::to_string(kMaxGraphLinks));
  for (int v = version; v < kGraphFormatVersion; ++v) upgraders()[v - 1](doc);
  doc["version"] = kGraphFormatVersion;
  return doc;
}

namespace {
Graph graphFromCheckedJson(const json& input, const NodeRegistry& registry, const std::string& source, int depth);
}  // namespace

Graph graphFromJson(const json& input, const NodeRegistry& registry, const std::string& source) {
  // Every field is checked by type on the way in; this is the net under those
  // checks, so a case they miss is still an error that names the file, never
  // an uncaught library exception.
  try {
    return graphFromCheckedJson(input, registry, source, 0);
  } catch (const json::exception& e) {
    throw GraphError(source + ": " + e.what());
  }
}

namespace {

// "instance": {"preset": NAME, "revision": N, "source_hash": HEX, "graph": {a graph document}}.
// Nesting is bounded (kMaxInstanceDepth), so this recursion is too.
GraphInstancePtr instanceFromJson(const json& v, const NodeRegistry& registry, const std::function<std::string(const std::string&)>& at,
                                  int depth) {
  if (!v.is_object()) throw GraphError(at("") + ": \"instance\" must be an object with \"preset\" and \"graph\", not " + jsonForMessage(v));
  if (depth >= kMaxInstanceDepth)
    throw GraphError(at("") + ": graph instances nested more than " + std::to_string(kMaxInstanceDepth) + " levels deep");
  if (!v.contains("preset") || !v["preset"].is_string())
    throw GraphError(at("/preset") + ": \"preset\" must be a string (the preset's name), not " +
                     (v.contains("preset") ? jsonForMessage(v["preset"]) : std::string("missing")));
  const int revision = v.contains("revision") ? exactVersion(v["revision"], 1, 1000000000, at("/revision") + ": \"revision\"") : 1;
  if (revision > 1000000000) throw GraphError(at("/revision") + ": \"revision\" is out of range");
  if (v.contains("source_hash") && !v["source_hash"].is_string())
    throw GraphError(at("/source_hash") + ": \"source_hash\" must be a string, not " + jsonForMessage(v["source_hash"]));
  if (!v.contains("graph")) throw GraphError(at("/graph") + ": the instance's contents (\"graph\", a graph document) are missing");
  Graph contents = graphFromCheckedJson(v["graph"], registry, at("/graph"), depth + 1);
  return makeGraphInstance(std::move(contents), v["preset"].get<std::string>(), revision, v.value("source_hash", std::string()), at("/graph"));
}

json instanceToJson(const GraphInstance& inst) {
  json v = {{"preset", inst.preset}, {"revision", inst.revision}};
  if (!inst.sourceHash.empty()) v["source_hash"] = inst.sourceHash;
  v["graph"] = graphToJson(inst.contents);
  return v;
}

Graph graphFromCheckedJson(const json& input, const NodeRegistry& registry, const std::string& source, int depth) {
  const json doc = upgradeGraphDocument(input, source);
  Graph g(registry);
  if (doc.contains("metadata")) {
    if (!doc["metadata"].is_object()) throw GraphError(source + ": \"metadata\" must be an object");
    g.metadata = doc["metadata"];
  }
  for (std::size_t i = 0; i < doc["nodes"].size(); ++i) {
    const json& n = doc["nodes"][i];
    const std::string at = "/nodes/" + std::to_string(i);
    // "g.json: node 3 (/nodes/3/id)" before the id is known, "node 'mold' (...)" after.
    auto byIndex = [&](const std::string& field) { return source + ": node " + std::to_string(i) + " (" + at + field + ")"; };
    auto valueText = [&](const char* field) { return n.contains(field) ? jsonForMessage(n[field]) : std::string("missing"); };
    if (!n.is_object())
      throw GraphError(byIndex("") + " must be an object with string fields \"id\" and \"type\", not " + jsonForMessage(n));
    if (!n.contains("id") || !n["id"].is_string()) throw GraphError(byIndex("/id") + ": \"id\" must be a string, not " + valueText("id"));
    const std::string id = n["id"].get<std::string>();
    auto byId = [&](const std::string& field) { return source + ": node '" + id + "' (" + at + field + ")"; };
    json params = n.value("params", json::object());
    if (!params.is_object()) throw GraphError(byId("/params") + ": \"params\" must be an object, not " + jsonForMessage(params));
    if (n.contains("instance")) {
      if (n.contains("type")) throw GraphError(byId("") + ": a node has a \"type\" or is an \"instance\", not both");
      GraphInstancePtr inst = instanceFromJson(n["instance"], registry, [&](const std::string& f) { return byId("/instance" + f); }, depth);
      try {
        g.addInstance(std::move(inst), id);
      } catch (const GraphError& e) {
        throw GraphError(source + ": " + e.what());
      }
    } else {
      if (!n.contains("type") || !n["type"].is_string())
        throw GraphError(byId("/type") + ": \"type\" must be a string, not " + valueText("type"));
      const std::string type = n["type"].get<std::string>();
      const NodeTypeInfo* info = registry.find(type);
      if (!info) throw GraphError(byId("/type") + ": unknown node type '" + type + "'");
      const std::string versionAt = byId("/type_version");
      const int typeVersion = n.contains("type_version") ? exactVersion(n["type_version"], 1, info->version, versionAt + ": \"type_version\"") : 1;
      if (typeVersion > info->version)
        throw GraphError(versionAt + ": written for " + type + " version " + n["type_version"].dump() + ", newer than this program's version " +
                         std::to_string(info->version));
      for (int v = typeVersion; v < info->version; ++v)
        if (info->upgradeParams) info->upgradeParams(params, v);
      try {
        g.addNode(type, id);
      } catch (const GraphError& e) {
        throw GraphError(source + ": " + e.what());
      }
    }
    try {
      for (auto it = params.begin(); it != params.end(); ++it) {
        try {
          g.setParamJson(id, it.key(), it.value());
        } catch (const GraphError& e) {
          throw GraphError(std::string(e.what()) + " (" + at + "/params/" + it.key() + ")");
        }
      }
      if (n.contains("ui")) {
        if (!n["ui"].is_object()) throw GraphError("node '" + id + "' (" + at + "/ui): \"ui\" must be an object");
        g.setUi(id, n["ui"]);
      }
      if (n.contains("bypass")) {
        if (!n["bypass"].is_boolean())
          throw GraphError("node '" + id + "' (" + at + "/bypass): \"bypass\" must be true or false, not " + jsonForMessage(n["bypass"]));
        g.setBypassed(id, n["bypass"].get<bool>());
      }
    } catch (const GraphError& e) {
      throw GraphError(source + ": " + e.what());
    }
  }
  if (doc.contains("links")) {
    g.beginBulkLinks();
    // A file that links one input twice is ambiguous: refused, never "last wins".
    std::map<std::string, std::size_t> linkInto;
    for (std::size_t i = 0; i < doc["links"].size(); ++i) {
      const json& l = doc["links"][i];
      auto linkAt = [&](const std::string& field) { return source + ": link " + std::to_string(i) + " (/links/" + std::to_string(i) + field + ")"; };
      if (!l.is_object() || !l.contains("from") || !l.contains("to") || !l["from"].is_string() || !l["to"].is_string())
        throw GraphError(linkAt("") + ": needs string fields \"from\" and \"to\" (NODE.PORT)");
      if (l.contains("key") && !l["key"].is_string())
        throw GraphError(linkAt("/key") + ": \"key\" must be a string, not " + l["key"].dump());
      const std::string to = l["to"].get<std::string>(), key = l.contains("key") ? l["key"].get<std::string>() : "";
      if (linksRetiredInput(g, to)) continue;
      if (const auto [it, fresh] = linkInto.emplace(to + (key.empty() ? "" : "[" + key + "]"), i); !fresh)
        throw GraphError(linkAt("") + ": input '" + to + (key.empty() ? "" : "' key '" + key) + "' is already linked by link " +
                         std::to_string(it->second));
      try {
        g.connect(l["from"].get<std::string>(), to, key);
      } catch (const GraphError& e) {
        throw GraphError(linkAt("") + ": " + e.what());
      }
    }
    try {
      g.endBulkLinks();
    } catch (const GraphError& e) {
      throw GraphError(source + ": " + e.what());
    }
  }
  return g;
}
}  // namespace

json graphToJson(const Graph& g) {
  json nodes = json::array();
  json links = json::array();
  for (const auto& [id, n] : g.nodes()) {
    json params = json::object();
    for (const auto& [name, value] : n.params.values()) params[name] = paramToJson(value);
    json node = n.instance ? json{{"id", id}, {"instance", instanceToJson(*n.instance)}, {"params", params}}
                           : json{{"id", id}, {"type", n.type->name}, {"type_version", n.type->version}, {"params", params}};
    if (!n.ui.empty()) node["ui"] = n.ui;
    if (n.bypassed) node["bypass"] = true;
    nodes.push_back(std::move(node));
    for (const Link& l : n.inputs) {
      json link = {{"from", l.fromNode + "." + l.fromPort}, {"to", l.toNode + "." + l.toPort}};
      if (n.type->findInput(l.toPort)->multi) link["key"] = l.key;
      links.push_back(std::move(link));
    }
  }
  json doc = {{"format", "skingraph"}, {"version", kGraphFormatVersion}};
  if (!g.metadata.empty()) doc["metadata"] = g.metadata;
  doc["nodes"] = nodes;
  doc["links"] = links;
  return doc;
}

Graph loadGraph(const std::filesystem::path& path, const NodeRegistry& registry) {
  // Only a regular file of bounded size is read: a device (/dev/zero), a FIFO
  // or a huge file would hang or exhaust the process before any check.
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!ec && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
    throw GraphError(path.string() + ": not a regular file (a folder, device, FIFO or socket); a graph is a .json file");
  if (!ec && std::filesystem::exists(status) && std::filesystem::file_size(path, ec) > kMaxGraphFileBytes)
    throw GraphError(path.string() + ": larger than " + std::to_string(kMaxGraphFileBytes >> 20) + " MiB; graph files are small JSON documents");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw GraphError(path.string() + ": cannot open the graph file (" + errnoText() + ")");
  std::stringstream text;
  text << in.rdbuf();
  const json doc = parseJsonDocument(text.str(), path.string());
  Graph g = graphFromJson(doc, registry, path.string());
  g.baseDir = std::filesystem::absolute(path).parent_path();
  return g;
}

void saveGraph(const Graph& graph, const std::filesystem::path& path) {
  std::string text;
  try {
    text = graphToJson(graph).dump(2) + "\n";
  } catch (const json::exception& e) {
    // A parameter set from the command line may hold any bytes (a Latin-1 file
    // name); a graph file is UTF-8 JSON and cannot say them.
    throw GraphError(path.string() + ": cannot be saved: a parameter holds text that is not valid UTF-8 (" + e.what() +
                     "); the previous file is unchanged");
  }
  try {
    writeFileAtomically(path, text, {FileKind::Json});
  } catch (const std::runtime_error& e) {
    throw GraphError(e.what());
  }
}

}  // namespace skg
