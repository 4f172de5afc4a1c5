#include "FileReferences.h"

#include "ComputeContext.h"
#include "GraphInstance.h"

namespace skg {

namespace fs = std::filesystem;

std::vector<FileReference> inputFileReferences(const Graph& graph) {
  std::vector<FileReference> refs;
  // Instances' contents, level by level (never recursion): (graph, id prefix, depth).
  struct Level {
    const Graph* graph;
    std::string prefix;
    int depth;
  };
  std::vector<Level> work{{&graph, "", 0}};
  for (std::size_t w = 0; w < work.size(); ++w) {
    const Level level = work[w];
    for (const auto& [innerId, node] : level.graph->nodes()) {
      const std::string id = level.prefix + innerId;
      if (node.instance && level.depth < kMaxInstanceDepth) work.push_back({&node.instance->contents, id + "/", level.depth + 1});
      if (!node.type) continue;
      for (const ParamSpec& spec : node.type->params) {
        if (spec.type != ParamType::FilePath || spec.fileRole == FileRole::Write) continue;
        const ParamValue* v = node.params.find(spec.name);
        const auto* text = v ? std::get_if<std::string>(v) : nullptr;
        if (!text || text->empty()) continue;
        refs.push_back({id, spec.name, *text, resolveAgainst(graph.baseDir, *text), spec.fileRole == FileRole::ReadFolder});
      }
    }
  }
  return refs;
}

std::vector<FileReference> missingInputFiles(const Graph& graph) {
  std::vector<FileReference> missing;
  for (auto& ref : inputFileReferences(graph)) {
    std::error_code ec;
    const fs::file_status st = fs::status(ref.resolved, ec);
    const bool ok = ref.folder ? fs::is_directory(st) : fs::exists(st) && !fs::is_directory(st);
    if (!ok) missing.push_back(std::move(ref));
  }
  return missing;
}

std::string describeMissing(const FileReference& ref) {
  std::error_code ec;
  const fs::path shown = fs::absolute(ref.resolved, ec).lexically_normal();
  if (fs::exists(ref.resolved, ec))
    return ref.param + ": " + shown.string() + (ref.folder ? " is a file, not a folder" : " is a folder, not a file");
  return ref.param + ": " + (ref.folder ? "folder" : "file") + " not found: " + shown.string();
}

std::vector<PathChange> rebaseInputPaths(Graph& graph, const fs::path& newDir) {
  std::error_code ec;
  const fs::path to = fs::absolute(newDir, ec).lexically_normal();
  std::vector<PathChange> changes;
  for (const auto& [id, node] : graph.nodes())
    if (node.instance)
      if (std::shared_ptr<const GraphInstance> r = rebasedInstance(*node.instance, graph.baseDir, to)) changes.push_back({id, {}, {}, {}, r});
  for (const PathChange& c : changes) replaceInstance(graph, c.node, c.instance);
  for (const FileReference& ref : inputFileReferences(graph)) {
    if (ref.node.find('/') != std::string::npos) continue;  // inside an instance: rebased above
    if (fs::path(ref.value).is_absolute()) continue;
    const fs::path target = fs::absolute(ref.resolved, ec).lexically_normal();
    fs::path rel = target.lexically_relative(to);
    // No relative path between them (another root): name the file absolutely.
    const std::string after = (rel.empty() ? target : rel).generic_string();
    if (after == fs::path(ref.value).lexically_normal().generic_string()) continue;
    graph.setParam(ref.node, ref.param, ParamValue(after));
    changes.push_back({ref.node, ref.param, ref.value, after, nullptr});
  }
  return changes;
}

}  // namespace skg
