#pragma once
// skingraph-cook's command line, parsed into plain options.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "graph_runtime/CostLimits.h"

namespace skg {

struct ParamOverride {
  std::string node, param, text;  // from --set NODE.PARAM=TEXT; node empty: an exposed parameter
  std::string from = "--set";     // where it came from: "--set" or "--params FILE"
};

struct CookCommandLine {
  std::vector<std::string> args;      // as given, for the report's provenance
  std::filesystem::path graph;        // a graph file, or the name of a preset on the search path
  std::vector<ParamOverride> overrides;
  std::vector<std::filesystem::path> paramsFiles;  // --params: applied before every --set
  std::vector<std::string> only;      // --only: cook just these nodes (default: every sink)
  std::filesystem::path outputDir;
  std::filesystem::path reportPath;
  std::filesystem::path cacheDir;
  double cacheMaxGB = 10.0;           // --cache-max-gb: the disk cache's size limit (DiskCache.h)
  bool force = false;                 // --force: cook every sink, even one whose files are up to date
  bool fingerprintContent = false;    // --fingerprint content (graph_runtime/NodeHash.h)
  std::string dispatch;               // --dispatch slurm|local: a farm cook (app/dispatch/FarmDispatch.h)
  std::string partition;              // --partition (Slurm)
  std::vector<std::string> sbatchArgs;  // --sbatch-arg: passed to every sbatch
  std::vector<std::string> wedges;    // --wedge NODE.PARAM=v1,v2,...
  bool resume = false;                // --resume: jobs whose results the cache holds are not run
  int localJobs = 1;                  // --local-jobs: processes at once with --dispatch local
  std::string expectGraphHash;        // --expect-graph-hash: a farm job refuses a graph file edited since planning
  int threads = 0;
  double proxy = 1.0;  // --proxy: every resolution parameter scaled (graph_runtime/Proxy.h)
  // One cook per process: a result is kept only until its last consumer has
  // run, so by default nothing is cached in memory (peak memory is the live
  // set); --cache-dir is what carries results between runs.
  std::size_t cacheMB = 0;
  CostLimits limits;  // --max-seconds, --max-memory-gb (graph_runtime/CostLimits.h)
  bool listNodes = false;
  bool listPresets = false;
  bool help = false;
  bool version = false;
  bool quiet = false;
  std::string progress = "text";  // --progress text|json|none (CookProgress.h)
  double progressInterval = 2.0;  // --progress-interval: seconds between progress ticks
  bool terminal = false;          // stdout is a terminal (set by main): text progress is drawn live
  bool allowOutsideOutput = false;  // sinks may write outside --output-dir (graph_runtime/OutputPaths.h)
  bool stamp = false;               // output files record date and host (off: identical bytes every run)
};

// Throws std::invalid_argument with a message that names the bad argument.
CookCommandLine parseCookCommandLine(const std::vector<std::string>& args);
// The --report path of a command line that may not parse (so that an invalid
// one still gets its report), or empty.
std::filesystem::path reportPathOf(const std::vector<std::string>& args);
std::string cookUsage();
// "a,b,c" as its items; throws std::invalid_argument(emptyItemMessage) for an empty one ("a,,b", "").
std::vector<std::string> splitCommaList(const std::string& text, const std::string& emptyItemMessage);

}  // namespace skg
