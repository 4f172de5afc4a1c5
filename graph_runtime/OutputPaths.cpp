#include "OutputPaths.h"

#include <map>
#include <stdexcept>

#include "AtomicFile.h"
#include "Graph.h"

namespace skg {
namespace fs = std::filesystem;

namespace {

fs::path absoluteRoot(const OutputPolicy& policy) {
  std::error_code ec;
  fs::path root = policy.root.empty() ? fs::current_path(ec) : fs::absolute(policy.root, ec);
  if (ec) root = policy.root;
  return root.lexically_normal();
}

bool startsWithParent(const fs::path& relative) {
  return !relative.empty() && *relative.begin() == "..";
}

}  // namespace

fs::path resolveSandboxedOutput(const OutputPolicy& policy, const std::string& value) {
  const fs::path root = absoluteRoot(policy);
  const fs::path given(value);
  const fs::path resolved = (given.is_absolute() ? given : root / given).lexically_normal();
  if (resolved.filename().empty() || resolved.filename() == "." || resolved.filename() == "..")
    throw std::runtime_error("'" + value + "' names a folder, not a file");
  if (policy.allowOutside) return resolved;
  const fs::path inside = resolved.lexically_relative(root);
  if (given.is_absolute() && (inside.empty() || startsWithParent(inside)))
    throw std::runtime_error("'" + value + "' is an absolute path outside the output folder " + root.string() +
                             "; graphs write only inside it (write a relative path, or pass --allow-outside-output)");
  if (inside.empty() || startsWithParent(inside))
    throw std::runtime_error("'" + value + "' leaves the output folder " + root.string() +
                             " through '..'; graphs write only inside it (pass --allow-outside-output to allow it)");
  return resolved;
}

std::vector<std::string> outputPathProblems(const Graph& graph, const std::set<std::string>& nodes, const OutputPolicy& policy) {
  std::vector<std::string> problems;
  std::map<std::string, std::string> writers;  // final file -> "node 'a' parameter 'path'"
  for (const std::string& id : nodes) {
    const GraphNode& n = graph.node(id);
    for (const ParamSpec& spec : n.type->params) {
      if (spec.type != ParamType::FilePath || spec.fileRole != FileRole::Write) continue;
      const std::string& value = n.params.getString(spec.name);
      if (value.empty()) continue;
      const std::string who = "node '" + id + "' parameter '" + spec.name + "'";
      fs::path file;
      try {
        file = resolveSandboxedOutput(policy, value);
      } catch (const std::exception& e) {
        problems.push_back(who + ": " + e.what());
        continue;
      }
      // Links followed, so two names for one file are caught too.
      std::error_code ec;
      fs::path key = fs::weakly_canonical(followLinks(file), ec);
      if (ec) key = file;
      const auto [it, inserted] = writers.emplace(key.string(), who);
      if (!inserted)
        problems.push_back(it->second + " and " + who + " both write " + key.string() +
                           ": two writers of one file would race; give each its own path");
    }
  }
  return problems;
}

}  // namespace skg
