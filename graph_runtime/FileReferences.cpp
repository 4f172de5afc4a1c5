#include "FileReferences.h"

#include "ComputeContext.h"

namespace skg {

namespace fs = std::filesystem;

std::vector<FileReference> inputFileReferences(const Graph& graph) {
  std::vector<FileReference> refs;
  for (const auto& [id, node] : graph.nodes()) {
    if (!node.type) continue;
    for (const ParamSpec& spec : node.type->params) {
      if (spec.type != ParamType::FilePath || spec.fileRole == FileRole::Write) continue;
      const ParamValue* v = node.params.find(spec.name);
      const auto* text = v ? std::get_if<std::string>(v) : nullptr;
      if (!text || text->empty()) continue;
      refs.push_back({id, spec.name, *text, resolveAgainst(graph.baseDir, *text), spec.fileRole == FileRole::ReadFolder});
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
  for (const FileReference& ref : inputFileReferences(graph)) {
    if (fs::path(ref.value).is_absolute()) continue;
    const fs::path target = fs::absolute(ref.resolved, ec).lexically_normal();
    fs::path rel = target.lexically_relative(to);
    // No relative path between them (another root): name the file absolutely.
    const std::string after = (rel.empty() ? target : rel).generic_string();
    if (after == fs::path(ref.value).lexically_normal().generic_string()) continue;
    graph.setParam(ref.node, ref.param, ParamValue(after));
    changes.push_back({ref.node, ref.param, ref.value, after});
  }
  return changes;
}

}  // namespace skg
