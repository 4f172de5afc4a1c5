// Corpus cases made of text: graph files, every node type's parameters, and
// command lines (BadInputCorpus.h).
#include <fstream>

#include <nlohmann/json.hpp>

#include "BadInputCorpus.h"
#include "support/TestPaths.h"

namespace skg::test {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// A valid three-node chain: mold -> flatten -> out.png.
json baseGraph() {
  return json::parse(R"({"format":"skingraph","version":2,"nodes":[
    {"id":"mold","type":"VirtualMold","params":{"size":32}},
    {"id":"flat","type":"Flatten","params":{"block":9}},
    {"id":"save","type":"SaveImage","params":{"path":"out.png"}}],
   "links":[{"from":"mold.normals","to":"flat.normals"},{"from":"flat.normals","to":"save.image"}]})");
}

struct Writer {
  fs::path dir;
  int n = 0;
  std::vector<BadInputCase> cases;
  // Writes `text` as a new graph file; the case must name it and `culprit`.
  void add(const std::string& what, const std::string& text, std::vector<std::string> culprit, int exitCode = 2) {
    const std::string file = "g" + std::to_string(n++) + ".json";
    std::ofstream(dir / file, std::ios::binary) << text;
    if (exitCode == 2) culprit.insert(culprit.begin(), file);  // a node's failure names the node, not the file
    cases.push_back({"graph file: " + what, {(dir / file).string()}, std::move(culprit), exitCode});
  }
  void set(const std::string& what, const std::string& pointer, const json& value, std::vector<std::string> culprit, int exitCode = 2) {
    json g = baseGraph();
    g[json::json_pointer(pointer)] = value;
    add(what + " (" + pointer + " = " + value.dump().substr(0, 40) + ")", g.dump(), std::move(culprit), exitCode);
  }
  void erase(const std::string& what, const std::string& key, std::vector<std::string> culprit) {
    json g = baseGraph();
    g.erase(key);
    add(what, g.dump(), std::move(culprit));
  }
};

}  // namespace

std::vector<BadInputCase> graphFileCases(const fs::path& dir) {
  fs::create_directories(dir);
  Writer w;
  w.dir = dir;
  // The document.
  for (const json& v : {json(5), json(nullptr), json("other"), json::array(), json::object()})
    w.set("wrong format", "/format", v, {"format"});
  for (const json& v : {json("2"), json(2.5), json(-1), json(0), json(99), json(nullptr), json(true), json(1e300)})
    w.set("bad version", "/version", v, {"version"});
  for (const json& v : {json::object(), json("x"), json(5), json(nullptr)}) w.set("nodes not an array", "/nodes", v, {"nodes"});
  for (const json& v : {json::object(), json("x"), json(5)}) w.set("links not an array", "/links", v, {"links"});
  w.erase("no format", "format", {"format"});
  w.erase("no version", "version", {"version"});
  w.erase("no nodes", "nodes", {"nodes"});
  for (const char* text : {"[]", "\"graph\"", "5", "null", "true"}) w.add(std::string("not an object: ") + text, text, {});
  // A node.
  for (const json& v : {json(5), json(nullptr), json(""), json::array()}) w.set("bad node id", "/nodes/0/id", v, {"/nodes/0"});
  w.set("duplicate node id", "/nodes/0/id", "save", {"save"});
  for (const json& v : {json(5), json(nullptr), json("NoSuchNode"), json("")}) w.set("bad node type", "/nodes/0/type", v, {"/nodes/0/type"});
  for (const json& v : {json(5), json("x"), json::array()}) w.set("params not an object", "/nodes/0/params", v, {"mold"});
  for (const json& v : {json("x"), json(nullptr), json(1.5), json(-1), json(999)})
    w.set("bad type_version", "/nodes/0/type_version", v, {"mold", "/nodes/0/type_version"});
  for (const json& v : {json(5), json("x"), json(nullptr), json::array()}) w.set("node not an object", "/nodes/1", v, {"/nodes/1"});
  w.set("unknown parameter", "/nodes/0/params/sizes", 32, {"mold", "sizes"});
  w.set("parameter given a string", "/nodes/0/params/size", "big", {"/nodes/0/params/size"});
  w.set("parameter given an object", "/nodes/1/params/block", json::object(), {"/nodes/1/params/block"});
  // Links.
  for (const json& v : {json(5), json(nullptr), json("mold"), json("ghost.normals"), json("mold.nope"), json("")})
    w.set("bad link source", "/links/0/from", v, {"/links/0"});
  for (const json& v : {json(5), json(nullptr), json("flat"), json("ghost.normals"), json("flat.nope")})
    w.set("bad link target", "/links/0/to", v, {"/links/0"});
  for (const json& v : {json(5), json(nullptr), json("x"), json::array()}) w.set("link not an object", "/links/1", v, {"/links/1"});
  w.set("link key a number", "/links/0/key", 7, {"key"});
  w.set("self link", "/links/0", {{"from", "flat.normals"}, {"to", "flat.normals"}}, {"flat"});
  {
    json g = baseGraph();
    g["links"].push_back({{"from", "mold.normals"}, {"to", "save.image"}});
    w.add("an input linked twice", g.dump(), {"/links/2", "save.image", "already linked by link 1"});
    g = baseGraph();
    g["nodes"].push_back({{"id", "head"}, {"type", "DefaultHead"}});
    g["links"][1] = {{"from", "head.mesh"}, {"to", "save.image"}};
    w.add("a mesh into an image input", g.dump(), {"save.image"});
    g = baseGraph();
    g["links"].push_back({{"from", "flat.normals"}, {"to", "mold.normals"}});
    w.add("a link into an output", g.dump(), {"mold"});
  }
  // Depth, size and bytes.
  {
    json g = baseGraph();
    std::string text = g.dump();
    const std::string deep = std::string(20000, '[') + std::string(20000, ']');
    w.add("a parameter nested 20000 deep", std::string(text).replace(text.find("32"), 2, deep), {"nested more than 64 levels"});
    w.add("metadata nested 100000 deep",
          R"({"format":"skingraph","version":2,"metadata":)" + std::string(100000, '{') + std::string(100000, '}') + R"(,"nodes":[]})",
          {"nested more than 64 levels"});
    for (int cut : {1, 10, 40, 80, 120, 160, 200, 240, 280, 300})
      w.add("truncated at byte " + std::to_string(cut), text.substr(0, std::min<std::size_t>(cut, text.size() - 1)), {"JSON"});
    w.add("empty file", "", {"JSON"});
    w.add("only white space", "  \n\t ", {"JSON"});
    w.add("binary garbage", std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16), {"JSON"});
    w.add("a non-UTF-8 node id", std::string(text).replace(text.find("\"mold\""), 6, "\"m\xff\xfeold\""), {});
    w.add("a trailing comma", std::string(text).insert(text.rfind(']'), ","), {"JSON"});
    w.add("two documents", text + text, {"JSON"});
  }
  // Files that are not graph files.
  w.cases.push_back({"graph file: a folder", {dir.string()}, {dir.string()}, 2});
  w.cases.push_back({"graph file: missing", {(dir / "absent.json").string()}, {"absent.json"}, 2});
  w.cases.push_back({"graph file: /dev/zero", {"/dev/zero"}, {"/dev/zero"}, 2});
  fs::create_symlink("/dev/urandom", dir / "random.json");
  w.cases.push_back({"graph file: a link to /dev/urandom", {(dir / "random.json").string()}, {"random.json"}, 2});
  {
    std::ofstream big(dir / "sparse.json", std::ios::binary);
    big.seekp((65 << 20) - 1);
    big.put('}');
  }
  w.cases.push_back({"graph file: 65 MiB", {(dir / "sparse.json").string()}, {"sparse.json", "64 MiB"}, 2});
  // Graphs that parse but cannot be cooked.
  {
    json g = baseGraph();
    g["links"] = json::array();
    w.add("an unlinked required input", g.dump(), {"'save'", "'image'", "not connected"});
    g = baseGraph();
    g["nodes"].erase(2);
    g["links"].erase(1);
    w.add("no sink", g.dump(), {"no sink"});
    g = baseGraph();
    g["links"].push_back({{"from", "flat.normals"}, {"to", "flat.normals"}});
    w.add("a cycle", g.dump(), {"flat"});
    g = baseGraph();
    g["nodes"][2]["params"]["path"] = "/tmp/skingraph-corpus-outside.png";
    w.add("an absolute output path", g.dump(), {"save", "outside"});
    g["nodes"][2]["params"]["path"] = "../up.png";
    w.add("an output path leaving the folder", g.dump(), {"save", "outside"});
    g["nodes"][2]["params"]["path"] = "out.txt";
    w.add("an output format nobody writes", g.dump(), {"'save'", "out.txt"}, 1);
    g = baseGraph();
    g["nodes"].push_back({{"id", "save2"}, {"type", "SaveImage"}, {"params", {{"path", "out.png"}}}});
    g["links"].push_back({{"from", "flat.normals"}, {"to", "save2.image"}});
    w.add("two sinks writing one file", g.dump(), {"save", "save2"});
  }
  return w.cases;
}

std::vector<BadInputCase> parameterCases(const fs::path& dir) {
  fs::create_directories(dir);
  const auto listing = runCommand(cookExecutable().string() + " --list-nodes");
  const json types = json::parse(listing.output)["types"];
  Writer w;
  w.dir = dir;
  for (const json& t : types) {
    for (const json& p : t["params"]) {
      const std::string type = p["type"], name = p["name"];
      std::vector<json> bad;
      if (type == "int") bad = {json("seven"), json(2.5)};
      else if (type == "float") bad = {json("x"), json::array({1})};
      else if (type == "bool") bad = {json(3)};
      else if (type == "enum") bad = {json("no_such_choice")};
      else if (type == "vec3") bad = {json::array({1, 2})};
      else if (type == "vec2") bad = {json("x")};
      else if (type == "color") bad = {json("#zz")};
      else if (type == "file" || type == "string") bad = {json(42)};
      else if (type == "points") bad = {json("x")};
      else bad = {json::object({{"?", 1}})};
      if (p.contains("max") && (type == "int" || type == "float")) bad.push_back(p["max"].get<double>() * 10 + 1);
      if (p.contains("min") && (type == "int" || type == "float") && p["min"].get<double>() > -1e300) bad.push_back(p["min"].get<double>() - 1);
      for (const json& v : bad) {
        json g = {{"format", "skingraph"}, {"version", 2}, {"nodes", json::array({{{"id", "n"}, {"type", t["name"]}, {"params", {{name, v}}}}})}};
        w.add(t["name"].get<std::string>() + "." + name + " = " + v.dump(), g.dump(), {"/nodes/0/params/" + name});
      }
    }
  }
  for (auto& c : w.cases) c.name = "parameter: " + c.name.substr(std::string("graph file: ").size());
  return w.cases;
}

std::vector<BadInputCase> commandLineCases(const fs::path& dir) {
  fs::create_directories(dir);
  const std::string graph = (dir / "graph.json").string();
  std::ofstream(graph) << baseGraph().dump();
  std::vector<BadInputCase> cases;
  auto add = [&](const std::string& what, std::vector<std::string> args, std::vector<std::string> culprit, int exitCode = 2) {
    cases.push_back({"command line: " + what, std::move(args), std::move(culprit), exitCode});
  };
  for (const std::string set : {"mold.size=abc", "mold.size=", "mold=3", ".size=3", "mold.size", "ghost.size=3", "mold.ghost=3",
                                "mold.size=1e400", "mold.size=99999", "save.bit_depth=12", "save.path=", "flat.block=[[[[[[1]]]]]]",
                                "mold.region=elbow", "mold.cast_shadows=perhaps", "=3"})
    add("--set " + set, {graph, "--set", set}, {"--set", set.substr(0, set.find('='))});
  add("--set with nested brackets", {graph, "--set", "mold.size=" + std::string(100000, '[')}, {"--set mold.size", "(100000 characters)"});
  for (const std::string v : {"0", "-1", "abc", "99999", ""}) add("--threads " + v, {graph, "--threads", v}, {"--threads"});
  for (const std::string v : {"0", "2", "abc", "-0.5", "nan"}) add("--proxy " + v, {graph, "--proxy", v}, {"--proxy"});
  for (const std::string v : {"-1", "abc", "1e30"}) add("--cache-mb " + v, {graph, "--cache-mb", v}, {"--cache-mb"});
  for (const std::string v : {"0", "x", "-3"}) add("--max-seconds " + v, {graph, "--max-seconds", v}, {"--max-seconds"});
  for (const std::string v : {"0", "lots"}) add("--max-memory-gb " + v, {graph, "--max-memory-gb", v}, {"--max-memory-gb"});
  for (const std::string flag : {"--set", "--report", "--cache-dir", "--threads", "--proxy"})
    add(flag + " without a value", {graph, flag}, {flag});
  add("an unknown option", {graph, "--frobnicate"}, {"--frobnicate"});
  add("two graph files", {graph, graph}, {"only one graph"});
  add("no graph file", {}, {"no graph file"});
  add("--cache-dir is a file", {graph, "--cache-dir", graph}, {"--cache-dir"});
  return cases;
}

}  // namespace skg::test
