#include "Document.h"

#include <cstdlib>
#include <fstream>

#include <QStandardPaths>

#include "graph_runtime/GraphFile.h"
#include "graph_runtime/Hash.h"

namespace skg {

namespace fs = std::filesystem;

void saveDocument(const Graph& graph, const fs::path& path) { saveGraph(graph, path); }

fs::path autosaveDir() {
  if (const char* env = std::getenv("SKINGRAPH_AUTOSAVE_DIR"); env && *env) return env;
  const QString base = QStandardPaths::writableLocation(QStandardPaths::GenericDataLocation);
  return fs::path(base.toStdString()) / "skingraph" / "autosave";
}

fs::path autosavePathFor(const fs::path& document, const std::string& windowTag) {
  Hasher h;
  h.append(document.empty() ? "untitled:" + windowTag : fs::absolute(document).lexically_normal().string());
  const std::string stem = document.empty() ? "untitled" : document.stem().string();
  return autosaveDir() / (stem + "-" + h.finish().hex().substr(0, 12) + ".autosave.json");
}

void writeAutosave(const Graph& graph, const fs::path& document, const fs::path& autosaveFile) {
  fs::create_directories(autosaveFile.parent_path());
  nlohmann::json doc = graphToJson(graph);
  doc["metadata"]["autosave_of"] = document.empty() ? std::string() : fs::absolute(document).string();
  writeFileAtomically(autosaveFile, doc.dump(1));
}

std::vector<Recovery> findRecoveries() {
  std::vector<Recovery> found;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(autosaveDir(), ec)) {
    const std::string name = e.path().filename().string();
    if (!e.is_regular_file() || name.size() < 14 || name.substr(name.size() - 14) != ".autosave.json") continue;
    Recovery r;
    r.autosaveFile = e.path();
    r.written = e.last_write_time();
    try {
      std::ifstream in(e.path());
      const nlohmann::json doc = nlohmann::json::parse(in);
      r.document = doc.at("metadata").value("autosave_of", std::string());
    } catch (const std::exception&) {
      continue;  // not readable: not offered
    }
    found.push_back(r);
  }
  std::sort(found.begin(), found.end(), [](const Recovery& a, const Recovery& b) { return a.written > b.written; });
  return found;
}

Graph loadRecovery(const Recovery& recovery, const NodeRegistry& registry) {
  Graph g = loadGraph(recovery.autosaveFile, registry);
  g.metadata.erase("autosave_of");
  g.baseDir = recovery.document.empty() ? fs::current_path() : recovery.document.parent_path();
  return g;
}

}  // namespace skg
