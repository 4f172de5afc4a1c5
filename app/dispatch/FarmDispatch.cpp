#include "FarmDispatch.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <set>
#include <sstream>

#include "CookReport.h"
#include "CookRunner.h"
#include "CookSignals.h"
#include "FarmBackend.h"
#include "FarmPlan.h"
#include "graph_runtime/Runtime.h"

namespace skg {
namespace {

namespace fs = std::filesystem;

// The options a job must not inherit from the dispatching command line: the
// dispatch itself, and what each job is given its own of.
const std::set<std::string> kDispatchOptionsWithValue = {"--dispatch", "--partition", "--wedge", "--local-jobs", "--sbatch-arg",
                                                         "--report",   "--only",      "--progress", "--progress-interval",
                                                         "--cache-dir", "--output-dir"};
const std::set<std::string> kDispatchFlags = {"--resume", "--quiet", "-q"};

std::vector<std::string> inheritedArgs(const std::vector<std::string>& args) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const std::string flag = a.substr(0, a.find('='));
    if (kDispatchFlags.count(a)) continue;
    if (kDispatchOptionsWithValue.count(flag)) {
      if (a.find('=') == std::string::npos) ++i;  // "--flag value"
      continue;
    }
    out.push_back(a);
  }
  return out;
}

std::string runName() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", &tm);
  return std::string(stamp) + "-" + std::to_string(::getpid());
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ",") + x;
  return s;
}

}  // namespace

int runDispatch(const CookCommandLine& cl, const NodeRegistry& registry, std::ostream& out, std::ostream& err) {
  CookProvenance provenance;
  provenance.args = cl.args;
  provenance.graph = cl.graph;
  auto finish = [&](int code, const std::string& message, nlohmann::json jobs) {
    if (!message.empty()) err << "skingraph-cook: " << message << "\n";
    nlohmann::json report = {{"graph", provenance.graph.string()}, {"ok", code == 0},       {"exit_code", code},
                             {"dispatch", cl.dispatch},           {"jobs", std::move(jobs)}, {"provenance", provenanceJson(provenance)}};
    if (!message.empty()) report["error"] = message;
    if (!writeReport(cl, std::move(report), err) && code == kCookOk) code = kCookNodeFailed;
    return code;
  };

  // The output and cache folders every job shares, absolute: jobs run elsewhere.
  std::error_code ec;
  const fs::path outputDir = fs::absolute(cl.outputDir.empty() ? fs::current_path(ec) : cl.outputDir, ec);
  const fs::path cacheDir = fs::absolute(cl.cacheDir.empty() ? outputDir / ".skingraph-cache" : cl.cacheDir, ec);
  CookCommandLine base = cl;
  base.outputDir = outputDir;

  // Plan, checking the graph (and every wedge variant) as a local cook would.
  FarmPlan plan;
  std::vector<PreparedCook> variantsPrepared;
  std::optional<PreparedCook> prepared;
  try {
    prepared.emplace(prepareCook(base, registry, provenance, err));
    if (cl.wedges.empty()) {
      plan = planFarmCook(prepared->graph, prepared->sinks);
    } else {
      std::vector<WedgeAxis> axes;
      for (const std::string& w : cl.wedges) axes.push_back(parseWedge(w));
      std::vector<WedgeVariant> variants = wedgeVariants(axes);
      const PresetInfo preset = presetInfo(prepared->graph, provenance.graph.string());
      std::vector<std::string> varied;
      for (const WedgeAxis& a : axes) {
        if (!a.node.empty()) {
          if (!prepared->graph.hasNode(a.node)) throw GraphError("--wedge: no node '" + a.node + "' in " + provenance.graph.string());
          varied.push_back(a.node);
          continue;
        }
        bool found = false;
        for (const ExposedParam& e : preset.exposed)
          if (e.name == a.param) {
            for (const auto& [node, param] : e.targets) varied.push_back(node);
            found = true;
          }
        if (!found) throw GraphError("--wedge: '" + a.param + "' is neither NODE.PARAM nor an exposed parameter of " + provenance.graph.string());
      }
      for (const WedgeVariant& v : variants) {
        CookCommandLine one = base;
        one.overrides.insert(one.overrides.end(), v.overrides.begin(), v.overrides.end());
        one.outputDir = outputDir / v.name;
        CookProvenance scratch;
        variantsPrepared.push_back(prepareCook(one, registry, scratch, err));
      }
      plan = planWedge(prepared->graph, prepared->sinks, varied, std::move(variants));
    }
  } catch (const std::exception& e) {
    return finish(kCookInvalid, e.what(), nlohmann::json::array());
  }

  const fs::path runDir = outputDir / ".skingraph-farm" / runName();
  const nlohmann::json graphHash = graphFileHash(provenance.graph);
  std::unique_ptr<DiskCache> disk;
  try {
    fs::create_directories(runDir / "jobs");
    fs::create_directories(runDir / "logs");
    fs::create_directories(runDir / "reports");
    disk = std::make_unique<DiskCache>(cacheDir, static_cast<std::uint64_t>(cl.cacheMaxGB * double(1ull << 30)));
  } catch (const std::exception& e) {
    return finish(kCookInvalid, std::string("cannot prepare the farm folders: ") + e.what(), nlohmann::json::array());
  }
  const FingerprintMode mode = cl.fingerprintContent ? FingerprintMode::Content : FingerprintMode::Stat;

  // Each job's command lines (one per task), its script, and whether --resume skips it.
  const std::vector<std::string> inherited = inheritedArgs(cl.args);
  const fs::path self = executablePath();
  std::vector<FarmJobSpec> specs;
  std::vector<int> specOfJob(plan.jobs.size(), -1);
  nlohmann::json planJson = nlohmann::json::array();
  for (std::size_t j = 0; j < plan.jobs.size(); ++j) {
    const FarmJob& job = plan.jobs[j];
    const std::size_t tasks = job.perVariant ? plan.variants.size() : 1;
    std::vector<std::vector<std::string>> commands;
    bool done = cl.resume;
    for (std::size_t t = 0; t < tasks; ++t) {
      std::vector<std::string> argv{self.string()};
      argv.insert(argv.end(), inherited.begin(), inherited.end());
      fs::path taskOut = outputDir;
      std::string reportName = job.name;
      if (job.perVariant) {
        const WedgeVariant& v = plan.variants[t];
        for (const ParamOverride& o : v.overrides) argv.insert(argv.end(), {"--set", (o.node.empty() ? "" : o.node + ".") + o.param + "=" + o.text});
        taskOut = outputDir / v.name;
        reportName += "-" + v.name;
      }
      argv.insert(argv.end(), {"--output-dir", taskOut.string(), "--cache-dir", cacheDir.string(), "--only", joined(job.targets), "--report",
                               (runDir / "reports" / (reportName + ".json")).string(), "--progress-interval", "10"});
      if (graphHash.is_string()) argv.insert(argv.end(), {"--expect-graph-hash", graphHash.get<std::string>()});
      commands.push_back(std::move(argv));
      if (done) {
        // A job is done when the cache holds its targets' entries, or (sinks) their files are up to date.
        const PreparedCook& p = job.perVariant ? variantsPrepared[t] : *prepared;
        MemoryCache none(0);
        Evaluator ev(none);
        for (const std::string& target : job.targets) {
          const GraphNode& n = p.graph.node(target);
          // Hashes as the job's cook forms them (a sink's includes its output folder).
          if (n.type->sink) {
            done = done && disk->sinks().upToDate(ev.hashOf(p.graph, target, mode, taskOut)).has_value();
          } else {
            done = done && fs::exists(disk->entryPath(ev.hashOf(p.graph, target, mode, taskOut)), ec);
          }
        }
      }
    }
    nlohmann::json entry = {{"name", job.name}, {"targets", job.targets}, {"after", nlohmann::json::array()}, {"tasks", tasks}};
    for (int a : job.after) entry["after"].push_back(plan.jobs[a].name);
    if (done) {
      entry["state"] = "skipped (--resume: the cache holds its results)";
      out << "farm: " << job.name << " skipped: the cache holds its results" << std::endl;
      planJson.push_back(entry);
      continue;
    }
    std::ostringstream script;
    script << "#!/bin/bash\n# SkinGraph farm job '" << job.name << "' (" << runDir.filename().string()
           << "), written by skingraph-cook --dispatch: task N cooks its part into the shared cache.\n"
           << "task=\"${SLURM_ARRAY_TASK_ID:-${1:-0}}\"\ncase \"$task\" in\n";
    for (std::size_t t = 0; t < commands.size(); ++t) {
      script << "  " << t << ") exec";
      for (const std::string& a : commands[t]) script << " " << shellQuote(a);
      script << " ;;\n";
    }
    script << "  *) echo \"skingraph farm job " << job.name << ": no task $task\" >&2; exit 2 ;;\nesac\n";
    const fs::path scriptPath = runDir / "jobs" / (job.name + ".sh");
    writeFileAtomically(scriptPath, script.str(), {FileKind::Text});
    fs::permissions(scriptPath, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec, fs::perm_options::add, ec);
    FarmJobSpec spec{job.name, scriptPath, tasks, job.perVariant, {}, runDir / "logs"};
    for (int a : job.after)
      if (specOfJob[a] >= 0) spec.after.push_back(specOfJob[a]);
    specOfJob[j] = static_cast<int>(specs.size());
    specs.push_back(std::move(spec));
    entry["commands"] = commands;
    entry["script"] = scriptPath.string();
    planJson.push_back(entry);
  }
  writeFileAtomically(runDir / "plan.json", nlohmann::json{{"graph", provenance.graph.string()}, {"jobs", planJson}}.dump(2) + "\n",
                      {FileKind::Json});
  out << "farm: " << plan.jobs.size() << " job(s) planned, " << specs.size() << " to run on " << cl.dispatch << "; plan in "
      << (runDir / "plan.json").string() << std::endl;

  std::vector<FarmJobOutcome> outcomes;
  int signal = 0;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    auto cancel = std::make_shared<CancelToken>();
    const CookSignalGuard signals(cancel);
    std::atomic<bool> stop{false};
    std::thread watcher;  // turns the signal into the backend's stop flag
    std::atomic<bool> over{false};
    watcher = std::thread([&] {
      while (!over) {
        if (cancel->cancelled()) stop = true;
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
    });
    FarmRunOptions options;
    options.partition = cl.partition;
    options.sbatchArgs = cl.sbatchArgs;
    options.localJobs = cl.localJobs;
    options.stop = &stop;
    const std::unique_ptr<FarmBackend> backend = cl.dispatch == "slurm" ? makeSlurmBackend() : makeLocalBackend();
    try {
      outcomes = backend->run(specs, options, out);
    } catch (...) {
      over = true;
      watcher.join();
      throw;
    }
    over = true;
    watcher.join();
    signal = signals.received();
  } catch (const std::exception& e) {
    return finish(kCookInvalid, e.what(), planJson);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // Per job: how each task ended, its log, its cook report's figures.
  bool ok = true;
  for (std::size_t j = 0, s = 0; j < plan.jobs.size(); ++j) {
    if (specOfJob[j] < 0) continue;
    nlohmann::json& entry = planJson[j];
    const FarmJobOutcome& o = outcomes[s++];
    entry["id"] = o.id;
    entry["task_results"] = nlohmann::json::array();
    for (std::size_t t = 0; t < o.tasks.size(); ++t) {
      const FarmTaskOutcome& task = o.tasks[t];
      entry["task_results"].push_back(
          {{"state", taskStateName(task.state)}, {"detail", task.detail}, {"log", task.log.string()}, {"seconds", task.seconds}});
      if (task.state == TaskState::Completed) continue;
      ok = false;
      err << "skingraph-cook: farm job " << plan.jobs[j].name << (o.tasks.size() > 1 ? "[" + std::to_string(t) + "]" : "") << " "
          << taskStateName(task.state) << (task.detail.empty() ? "" : " (" + task.detail + ")") << "; log: " << task.log.string() << "\n";
      std::ifstream log(task.log);
      std::vector<std::string> tail;
      for (std::string line; std::getline(log, line);) {
        tail.push_back(line);
        if (tail.size() > 8) tail.erase(tail.begin());
      }
      for (const std::string& line : tail) err << "    | " << line << "\n";
    }
  }
  const int code = signal ? 128 + signal : ok ? kCookOk : kCookNodeFailed;
  out << (ok ? "farm cook done" : "farm cook FAILED") << " in " << std::fixed << std::setprecision(1) << seconds << " s";
  if (!ok) out << "; run again with --resume to skip what the cache already holds";
  out << std::endl;
  return finish(code, signal ? "interrupted by signal " + std::to_string(signal) + ": the farm jobs were cancelled" : "", planJson);
}

}  // namespace skg
