#include "Document.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <sstream>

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
  // The window is part of the name: two editors on one document keep two
  // autosaves, and neither's clean close removes the other's live work.
  h.append(document.empty() ? "untitled:" + windowTag : fs::absolute(document).lexically_normal().string() + "\n" + windowTag);
  const std::string stem = document.empty() ? "untitled" : document.stem().string();
  return autosaveDir() / (stem + "-" + h.finish().hex().substr(0, 12) + ".autosave.json");
}

namespace {

fs::path ownerLockOf(const fs::path& autosaveFile) { return autosaveFile.string() + ".owner"; }

// Field 22 of /proc/PID/stat: when the process started, in clock ticks after
// boot. With the PID it names one process for the machine's uptime.
std::string processStartTime(long pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat;
  std::getline(in, stat);
  const auto close = stat.rfind(')');  // the command name may hold spaces and ')'
  if (close == std::string::npos) return {};
  std::istringstream fields(stat.substr(close + 1));
  std::string f;
  for (int i = 3; i <= 22 && fields >> f; ++i)
    if (i == 22) return f;
  return {};
}

void claimAutosave(const fs::path& autosaveFile) {
  const nlohmann::json owner = {{"host", hostName()}, {"pid", static_cast<long>(::getpid())}, {"start", processStartTime(::getpid())}};
  writeFileAtomically(ownerLockOf(autosaveFile), owner.dump() + "\n", {FileKind::Json});
}

}  // namespace

bool autosaveOwnerIsRunning(const fs::path& autosaveFile) {
  std::ifstream in(ownerLockOf(autosaveFile));
  if (!in) return false;
  nlohmann::json owner;
  try {
    owner = nlohmann::json::parse(in);
  } catch (const std::exception&) {
    return false;  // a torn or foreign lock owns nothing
  }
  if (!owner.is_object() || !owner.contains("pid") || !owner["pid"].is_number_integer() || !owner.contains("host") ||
      !owner["host"].is_string())
    return false;
  if (owner["host"].get<std::string>() != hostName()) return true;
  const long pid = owner["pid"].get<long>();
  if (pid <= 0 || (::kill(static_cast<pid_t>(pid), 0) != 0 && errno != EPERM)) return false;
  const std::string start = owner.contains("start") && owner["start"].is_string() ? owner["start"].get<std::string>() : "";
  return start.empty() || start == processStartTime(pid);
}

void releaseAutosave(const fs::path& autosaveFile) {
  std::error_code ec;
  fs::remove(ownerLockOf(autosaveFile), ec);
}

void discardAutosave(const fs::path& autosaveFile) {
  std::error_code ec;
  fs::remove(autosaveFile, ec);
  fs::remove(ownerLockOf(autosaveFile), ec);
}

void writeAutosave(const Graph& graph, const fs::path& document, const fs::path& autosaveFile) {
  fs::create_directories(autosaveFile.parent_path());
  claimAutosave(autosaveFile);  // first: the autosave is never there unowned while its window lives
  nlohmann::json doc = graphToJson(graph);
  doc["metadata"]["autosave_of"] = document.empty() ? std::string() : fs::absolute(document).string();
  writeFileAtomically(autosaveFile, doc.dump(1), {FileKind::Json});
}

std::vector<Recovery> findRecoveries() {
  std::vector<Recovery> found;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(autosaveDir(), ec)) {
    const std::string name = e.path().filename().string();
    if (!e.is_regular_file() || name.size() < 14 || name.substr(name.size() - 14) != ".autosave.json") continue;
    if (autosaveOwnerIsRunning(e.path())) continue;  // another window's live work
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
