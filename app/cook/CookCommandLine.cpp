#include "CookCommandLine.h"

#include <cstdlib>
#include <stdexcept>

namespace skg {
namespace {

long parseCount(const std::string& flag, const std::string& text, long min, long max) {
  std::size_t used = 0;
  long v = 0;
  try {
    v = std::stol(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty()) throw std::invalid_argument(flag + ": expected a whole number, got '" + text + "'");
  if (v < min || v > max)
    throw std::invalid_argument(flag + ": " + text + " is outside " + std::to_string(min) + ".." + std::to_string(max));
  return v;
}

// NODE.PARAM=VALUE, or NAME=VALUE for a preset's exposed parameter.
ParamOverride parseSet(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw std::invalid_argument("--set: expected NODE.PARAM=VALUE or NAME=VALUE, got '" + text + "'");
  const std::string lhs = text.substr(0, eq);
  const auto dot = lhs.find('.');
  if (dot == std::string::npos) return {"", lhs, text.substr(eq + 1)};
  if (dot == 0 || dot + 1 == lhs.size()) throw std::invalid_argument("--set: expected NODE.PARAM=VALUE, got '" + text + "'");
  return {lhs.substr(0, dot), lhs.substr(dot + 1), text.substr(eq + 1)};
}

}  // namespace

std::vector<std::string> splitCommaList(const std::string& text, const std::string& emptyItemMessage) {
  std::vector<std::string> items;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (item.empty()) throw std::invalid_argument(emptyItemMessage);
    items.push_back(std::move(item));
    if (comma == std::string::npos) return items;
    start = comma + 1;
  }
}

std::string cookUsage() {
  return "usage: skingraph-cook GRAPH.json|PRESET [options]\n"
         "       skingraph-cook --list-nodes | --list-presets | --version\n"
         "\n"
         "Cooks every sink node (SaveImage...) of a SkinGraph graph, headless. A name that is not a\n"
         "file (e.g. nose) is a preset on the search path (SKINGRAPH_PRESET_PATH, then the shipped ones).\n"
         "Paths inside a graph file are relative to its folder; paths on the command line (--set of a\n"
         "file parameter, --params, --output-dir, --report, --cache-dir) to the working folder.\n"
         "\n"
         "  --set NODE.PARAM=VALUE  override a parameter (repeatable); the value is parsed by the\n"
         "                          parameter's type: 1.5, true, name, 0.2,0.3, #ff8800 or JSON\n"
         "  --set NAME=VALUE        set a preset's exposed parameter\n"
         "  --params FILE.json      overrides as one JSON object: {\"NODE.PARAM\": value, \"NAME\": value};\n"
         "                          applied before the --set ones (repeatable)\n"
         "  --only NODE[,NODE...]   cook just these nodes and what they need (default: every sink)\n"
         "  --output-dir DIR        folder the outputs go to (created if needed; default: the working folder);\n"
         "                          a graph's output paths must stay inside it\n"
         "  --allow-outside-output  let the graph's output paths be absolute or leave --output-dir with '..'\n"
         "  --stamp                 record the date and host in written images (default: none, so the\n"
         "                          same graph and inputs give the same bytes on every run)\n"
         "  --report FILE.json      write a JSON report: per node status, seconds, cache use, files\n"
         "  --threads N             worker threads (default: all cores)\n"
         "  --proxy SCALE           quick look: every output size, patch, margin... scaled by SCALE in (0,1]\n"
         "  --cache-mb N            in-memory result cache budget in MiB (default 0: a result lives until\n"
         "                          its last consumer has run; the cook keeps nothing else in memory)\n"
         "  --cache-dir DIR         on-disk result cache, reused across runs and processes; a sink whose\n"
         "                          files already hold what it would write is not cooked again\n"
         "  --cache-max-gb G        size limit of --cache-dir, least recently used entries evicted (default 10)\n"
         "  --force                 cook every sink, even those whose files are up to date\n"
         "  --fingerprint MODE      how input files enter the cache keys: stat (default: path, size, time)\n"
         "                          or content (their bytes: machines mounting the data at other paths\n"
         "                          share entries)\n"
         "  --max-seconds S         refuse a node whose estimated computation exceeds S seconds (default 3600)\n"
         "  --max-memory-gb G       refuse a node whose estimated memory exceeds G GiB (default 3/4 of RAM)\n"
         "  --list-nodes            print every node type as JSON and exit\n"
         "  --list-presets          list the presets on the search path (presets/, then SKINGRAPH_PRESET_PATH)\n"
         "  --quiet                 no progress lines\n"
         "  --progress FORMAT       text (default): every --progress-interval, a line per node still\n"
         "                          computing (percent, elapsed, time left); json: only JSON lines on\n"
         "                          stdout (progress, done and finished events) for wrappers; none\n"
         "  --progress-interval S   seconds between progress lines (default 2)\n"
         "  --version               print the version and exit\n"
         "\n"
         "farm cooks (docs/farm.md):\n"
         "  --dispatch slurm|local  split the cook into jobs (one per expensive node, a prep job, a final\n"
         "                          sinks job) sharing --cache-dir (default OUTPUT/.skingraph-cache); slurm:\n"
         "                          sbatch with afterok dependencies; local: background processes\n"
         "  --partition P           Slurm partition\n"
         "  --sbatch-arg ARG        passed to every sbatch (repeatable): --account=..., --time=...\n"
         "  --wedge NODE.PARAM=v1,v2,...  cook every variant (repeatable: the cross product) into\n"
         "                          OUTPUT/<variant>/, as one job array after a job for the shared nodes\n"
         "  --resume                do not run the jobs whose results the cache already holds\n"
         "  --local-jobs N          with --dispatch local: jobs run at once (default 1)\n"
         "\n"
         "exit codes: 0 every sink cooked, 1 a node failed or the report could not be written,\n"
         "            2 invalid graph or command line, 130/143 interrupted (SIGINT/SIGTERM)\n";
}

namespace {

// A number in (0, max]; the message names the flag and the text.
double parsePositive(const std::string& flag, const std::string& text, double max, const std::string& what = "a number",
                     const std::string& example = "") {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end || !(v > 0.0 && v <= max))
    throw std::invalid_argument(flag + ": '" + text + "' is not " + what + " in (0, " + std::to_string(static_cast<long long>(max)) + "]" +
                                example);
  return v;
}

}  // namespace

CookCommandLine parseCookCommandLine(const std::vector<std::string>& args) {
  CookCommandLine cl;
  cl.args = args;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](const std::string& flag) -> std::string {
      if (i + 1 >= args.size()) throw std::invalid_argument(flag + " needs a value");
      return args[++i];
    };
    auto inlineOr = [&](const std::string& flag, std::string& out) {
      if (a.rfind(flag + "=", 0) == 0) {
        out = a.substr(flag.size() + 1);
        return true;
      }
      if (a == flag) {
        out = value(flag);
        return true;
      }
      return false;
    };
    std::string v;
    if (a == "--help" || a == "-h") cl.help = true;
    else if (a == "--version") cl.version = true;
    else if (a == "--list-nodes") cl.listNodes = true;
    else if (a == "--list-presets") cl.listPresets = true;
    else if (a == "--quiet" || a == "-q") cl.quiet = true;
    else if (a == "--allow-outside-output") cl.allowOutsideOutput = true;
    else if (a == "--stamp") cl.stamp = true;
    else if (a == "--force") cl.force = true;
    else if (a == "--resume") cl.resume = true;
    else if (inlineOr("--dispatch", v)) {
      if (v != "slurm" && v != "local") throw std::invalid_argument("--dispatch: expected slurm or local, got '" + v + "'");
      cl.dispatch = v;
    } else if (inlineOr("--partition", v)) cl.partition = v;
    else if (inlineOr("--sbatch-arg", v)) cl.sbatchArgs.push_back(v);
    else if (inlineOr("--wedge", v)) cl.wedges.push_back(v);
    else if (inlineOr("--local-jobs", v)) cl.localJobs = static_cast<int>(parseCount("--local-jobs", v, 1, 256));
    else if (inlineOr("--set", v)) cl.overrides.push_back(parseSet(v));
    else if (inlineOr("--params", v)) {
      if (v.empty()) throw std::invalid_argument("--params needs a file name");
      cl.paramsFiles.emplace_back(v);
    } else if (inlineOr("--only", v)) {
      cl.only = splitCommaList(v, "--only: expected NODE[,NODE...], got '" + v + "'");
    } else if (inlineOr("--progress", v)) {
      if (v != "text" && v != "json" && v != "none")
        throw std::invalid_argument("--progress: expected text, json or none, got '" + v + "'");
      cl.progress = v;
    } else if (inlineOr("--progress-interval", v)) {
      cl.progressInterval = parsePositive("--progress-interval", v, 3600.0, "a number of seconds");
    } else if (inlineOr("--output-dir", v)) cl.outputDir = v;
    else if (inlineOr("--report", v)) cl.reportPath = v;
    else if (inlineOr("--cache-dir", v)) cl.cacheDir = v;
    else if (inlineOr("--expect-graph-hash", v)) cl.expectGraphHash = v;
    else if (inlineOr("--cache-max-gb", v)) cl.cacheMaxGB = parsePositive("--cache-max-gb", v, 1e6, "a size in GiB");
    else if (inlineOr("--fingerprint", v)) {
      if (v != "stat" && v != "content") throw std::invalid_argument("--fingerprint: expected stat or content, got '" + v + "'");
      cl.fingerprintContent = v == "content";
    }
    else if (inlineOr("--threads", v)) cl.threads = static_cast<int>(parseCount("--threads", v, 1, 1024));
    else if (inlineOr("--proxy", v)) {
      cl.proxy = parsePositive("--proxy", v, 1.0, "a scale", " (e.g. 0.25)");
    } else if (inlineOr("--max-seconds", v)) {
      cl.limits.maxSeconds = parsePositive("--max-seconds", v, 1e9);
    } else if (inlineOr("--max-memory-gb", v)) {
      cl.limits.maxBytes = parsePositive("--max-memory-gb", v, 1e6) * double(1ull << 30);
    } else if (inlineOr("--cache-mb", v)) cl.cacheMB = static_cast<std::size_t>(parseCount("--cache-mb", v, 0, 1 << 24));
    else if (!a.empty() && a[0] == '-') throw std::invalid_argument("unknown option '" + a + "'");
    else if (cl.graph.empty()) cl.graph = a;
    else throw std::invalid_argument("only one graph file can be cooked at a time (got '" + cl.graph.string() + "' and '" + a + "')");
  }
  if (!cl.help && !cl.version && !cl.listNodes && !cl.listPresets && cl.graph.empty())
    throw std::invalid_argument("no graph file given");
  if (cl.dispatch.empty()) {
    if (!cl.wedges.empty()) throw std::invalid_argument("--wedge needs --dispatch slurm or --dispatch local");
    if (cl.resume) throw std::invalid_argument("--resume needs --dispatch slurm or --dispatch local");
  }
  return cl;
}

std::filesystem::path reportPathOf(const std::vector<std::string>& args) {
  std::filesystem::path path;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--report" && i + 1 < args.size()) path = args[++i];
    else if (args[i].rfind("--report=", 0) == 0) path = args[i].substr(9);
  }
  return path;
}

}  // namespace skg
