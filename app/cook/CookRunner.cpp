#include "CookRunner.h"

#include <sys/resource.h>

#include <iomanip>
#include <iostream>
#include <mutex>
#include <set>

#include <opencv2/core.hpp>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include "CookInputs.h"
#include "CookProgress.h"
#include "CookReport.h"
#include "CookSignals.h"
#include "graph_runtime/JsonText.h"
#include "graph_runtime/Runtime.h"
#include "graph_runtime/Version.h"

namespace skg {

bool writeReport(const CookCommandLine& cl, nlohmann::json report, std::ostream& err) {
  if (cl.reportPath.empty()) return true;
  try {
    escapeInvalidUtf8InPlace(report);  // file names and messages are bytes, JSON is UTF-8
    writeFileAtomically(cl.reportPath, report.dump(2) + "\n", {FileKind::Json});
    return true;
  } catch (const std::exception& e) {
    err << "skingraph-cook: cannot write the report: " << e.what() << "\n";
    return false;
  }
}

namespace {

// A node's type for messages; inner nodes of graph instances ("nose/grow") included.
std::string typeNameOf(const Graph& graph, const std::string& id) {
  const GraphNode* n = findNodeDeep(graph, id);
  return n ? n->type->name : std::string("?");
}

// The report of a cook that never started: what was wrong with the graph or
// the command line.
nlohmann::json invalidCookReport(const std::string& message, const CookProvenance& provenance) {
  return {{"graph", provenance.graph.string()}, {"ok", false},
          {"exit_code", kCookInvalid},       {"error", message},
          {"nodes", nlohmann::json::object()}, {"provenance", provenanceJson(provenance)}};
}

// Every preset on the search path with its exposed parameters; same-named
// presets are listed and warned about, never shadowed silently.
int listPresets(const NodeRegistry& registry, std::ostream& out, std::ostream& err) {
  for (const PresetEntry& p : findPresets(presetSearchPath(shippedPresetDir()))) {
    out << p.name << "  " << p.path.string() << "\n";
    for (const auto& other : p.shadowing) {
      out << "  also named '" << p.name << "': " << other.string() << " (not used: the first on the search path wins)\n";
      err << "skingraph-cook: warning: two presets named '" << p.name << "': " << p.path.string() << " and " << other.string() << "\n";
    }
    try {
      const Graph g = loadGraph(p.path, registry);
      const PresetInfo info = presetInfo(g, p.path.string());
      for (const ExposedParam& e : info.exposed) {
        const auto& [node, param] = e.targets.front();
        const ParamSpec& spec = *g.node(node).type->findParam(param);
        out << "    " << e.name << " (" << paramTypeName(spec.type) << ", default " << paramToJson(*g.node(node).params.find(param)).dump();
        if (e.min || spec.min) out << ", min " << (e.min ? *e.min : *spec.min);
        if (e.max || spec.max) out << ", max " << (e.max ? *e.max : *spec.max);
        out << "): " << e.doc << "\n";
      }
      for (const PresetOutput& o : info.outputs) out << "    output " << o.name << " <- " << o.node << "." << o.port << "\n";
    } catch (const std::exception& e) {
      // One bad file on a shared preset folder must not take the listing down.
      out << "    (cannot be read: " << e.what() << ")\n";
      err << "skingraph-cook: warning: preset " << p.path.string() << " cannot be read: " << e.what() << "\n";
    }
  }
  return kCookOk;
}

}  // namespace

PreparedCook prepareCook(const CookCommandLine& cl, const NodeRegistry& registry, CookProvenance& provenance, std::ostream& err) {
  PreparedCook p{Graph(registry), {}, {}, OutputPolicy{cl.outputDir, cl.allowOutsideOutput, cl.stamp}};
  provenance.graph = resolveGraphArgument(cl.graph, shippedPresetDir(), err);
  p.graph = loadGraph(provenance.graph, registry);
  const PresetInfo preset = presetInfo(p.graph, provenance.graph.string());
  for (const auto& file : cl.paramsFiles)
    for (ParamOverride& o : readParamsFile(file)) provenance.overrides.push_back(std::move(o));
  provenance.overrides.insert(provenance.overrides.end(), cl.overrides.begin(), cl.overrides.end());
  applyOverrides(p.graph, preset, provenance.overrides);
  if (cl.proxy < 1.0) p.graph = proxyGraph(p.graph, cl.proxy);
  if (!cl.expectGraphHash.empty() && graphFileHash(provenance.graph) != cl.expectGraphHash)
    throw GraphError(provenance.graph.string() + " changed since the farm cook was planned (its content hash is no longer " +
                     cl.expectGraphHash + "): resubmit the cook");
  p.sinks = p.graph.sinks();
  if (!cl.only.empty()) {
    for (const std::string& id : cl.only)
      if (!p.graph.hasNode(id)) throw GraphError("--only: no node '" + id + "' in " + provenance.graph.string());
    p.sinks = cl.only;
  }
  if (p.sinks.empty()) throw GraphError(provenance.graph.string() + ": the graph has no sink node (SaveImage...) to cook");
  p.used = p.graph.upstream(p.sinks);
  std::string problems;
  for (const std::string& problem : p.graph.validate(p.used)) problems += "\n  " + problem;
  for (const std::string& problem : outputPathProblems(p.graph, p.used, p.outputs)) problems += "\n  " + problem;
  if (!problems.empty()) throw GraphError(provenance.graph.string() + ": the graph cannot be cooked:" + problems);
  return p;
}

int reportInvalidCommandLine(const std::vector<std::string>& args, const std::string& message, std::ostream& err) {
  CookCommandLine cl;
  cl.reportPath = reportPathOf(args);
  CookProvenance provenance;
  provenance.args = args;
  writeReport(cl, invalidCookReport("command line: " + message, provenance), err);
  return kCookInvalid;
}

int runCook(const CookCommandLine& cl, const NodeRegistry& registry, std::ostream& out, std::ostream& err) {
  CookProvenance provenance;
  provenance.args = cl.args;
  provenance.graph = cl.graph;
  if (cl.help) {
    out << cookUsage();
    return kCookOk;
  }
  if (cl.version) {
    out << "skingraph-cook " << skingraphVersionLine() << "\n";
    return kCookOk;
  }
  if (cl.listNodes) {
    out << registry.describe().dump(2) << "\n";
    return kCookOk;
  }
  if (cl.listPresets) return listPresets(registry, out, err);
  // A cook that cannot start (or stops as invalid): the message, the report, exit 2.
  auto invalid = [&](const std::string& message) {
    err << "skingraph-cook: " << message << "\n";
    writeReport(cl, invalidCookReport(message, provenance), err);
    return kCookInvalid;
  };

  std::optional<PreparedCook> prepared;
  try {
    prepared.emplace(prepareCook(cl, registry, provenance, err));
  } catch (const GraphError& e) {
    return invalid(e.what());
  }
  const Graph& graph = prepared->graph;
  const std::vector<std::string>& sinks = prepared->sinks;
  const std::set<std::string>& used = prepared->used;
  const OutputPolicy& outputs = prepared->outputs;

  const int threads = cl.threads > 0 ? cl.threads : tbb::info::default_concurrency();
  provenance.threads = threads;
  tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  cv::setNumThreads(threads);

  std::unique_ptr<DiskCache> disk;
  if (!cl.cacheDir.empty()) {
    try {
      disk = std::make_unique<DiskCache>(cl.cacheDir, static_cast<std::uint64_t>(cl.cacheMaxGB * double(1ull << 30)));
    } catch (const std::exception& e) {
      return invalid(std::string("--cache-dir: ") + e.what());
    }
  }
  if (!cl.outputDir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(cl.outputDir, ec);
    if (ec) return invalid("--output-dir " + cl.outputDir.string() + ": " + ec.message());
  }

  MemoryCache cache(cl.cacheMB * 1024 * 1024);
  StatusBoard board;  // the kernels' progress, for CookProgress
  Evaluator evaluator(cache, disk.get(), &board);
  CookOptions options;
  options.threads = threads;
  options.outputs = outputs;
  options.limits = cl.limits;
  options.cancel = std::make_shared<CancelToken>();
  options.skipUpToDateSinks = !cl.force;
  options.fingerprint = cl.fingerprintContent ? FingerprintMode::Content : FingerprintMode::Stat;
  std::size_t total = used.size();  // until the cook says how many it visits
  std::mutex printMutex;
  std::size_t done = 0;
  // JSON progress makes stdout machine-readable: no human lines then.
  const bool json = cl.progress == "json";
  const bool textLines = !cl.quiet && !json;
  const ProgressFormat format = json                                   ? ProgressFormat::Json
                                : !textLines || cl.progress != "text" ? ProgressFormat::None
                                : cl.terminal                         ? ProgressFormat::Live
                                                                      : ProgressFormat::Text;
  CookProgress progress(board, out, printMutex, format, cl.progressInterval);
  options.onPlanned = [&](std::size_t visited) {
    std::lock_guard lock(printMutex);
    total = visited;
  };
  options.onNodeDone = [&](const std::string& id, const NodeStatus& s) {
    progress.nodeDone(id, s);
    std::lock_guard lock(printMutex);
    ++done;
    if (!textLines) return;
    progress.clearLive();  // the line goes above the live ones
    const int width = static_cast<int>(std::to_string(total).size());
    out << "[" << std::setw(width) << done << "/" << total << "] " << std::left << std::setw(18) << id << std::right << " "
        << std::left << std::setw(18) << typeNameOf(graph, id) << std::right << " " << reportStatusOf(s);
    if (s.source == ResultSource::Computed) out << " " << std::fixed << std::setprecision(3) << s.seconds << " s";
    if (!s.message.empty()) out << ": " << s.message;
    out << std::endl;
  };

  CookResult result;
  int signal = 0;
  try {
    const CookSignalGuard signals(options.cancel);
    result = evaluator.cook(graph, sinks, options);
    if (disk) disk->flush();  // a job's results are in the shared cache before it reports
    progress.stop();
    signal = signals.received();
  } catch (const GraphError& e) {
    return invalid(e.what());
  }
  int code = signal ? 128 + signal : result.ok ? kCookOk : kCookNodeFailed;
  nlohmann::json report = makeCookReport(graph, provenance.graph, result, code, threads, cache.stats());
  report["provenance"] = provenanceJson(provenance);
  // What a farm job must ask its scheduler for (docs/farm.md).
  rusage usage{};
  if (::getrusage(RUSAGE_SELF, &usage) == 0) report["peak_memory_bytes"] = static_cast<std::int64_t>(usage.ru_maxrss) * 1024;
  if (!writeReport(cl, std::move(report), err) && code == kCookOk)
    code = kCookNodeFailed;
  if (signal) err << "skingraph-cook: interrupted by signal " << signal << ": the cook was cancelled\n";

  for (const auto& [id, s] : result.nodes)
    if (s.state == NodeState::Error) err << "skingraph-cook: node '" << id << "' (" << typeNameOf(graph, id) << ") failed: " << s.message << "\n";
  if (json) {
    std::lock_guard lock(printMutex);
    out << nlohmann::json{{"event", "finished"}, {"exit_code", code}, {"seconds", result.seconds}, {"computed", result.computed},
                          {"cached", result.fromCache}, {"up_to_date", result.upToDate}}
               .dump()
        << std::endl;
  } else if (!cl.quiet) {
    out << (result.ok ? "cooked " : "FAILED: cooked ") << result.computed << " node(s), " << result.fromCache << " from cache, ";
    if (result.upToDate) out << result.upToDate << " sink(s) up to date, ";
    out << "in " << std::fixed << std::setprecision(2) << result.seconds << " s\n";
    for (const bool upToDate : {false, true}) {
      std::size_t nFiles = 0;
      for (const auto& [id, s] : result.nodes) {
        if ((s.source == ResultSource::UpToDate) != upToDate) continue;
        for (const auto& f : s.filesWritten) {
          if (nFiles++ == 0) out << (upToDate ? "up to date (not rewritten):\n" : "wrote:\n");
          out << "  " << f << "\n";
        }
      }
    }
    if (!cl.reportPath.empty()) out << "report: " << cl.reportPath.string() << "\n";
  }
  return code;
}

}  // namespace skg
