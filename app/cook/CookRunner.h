#pragma once
#include <iosfwd>
#include <set>
#include <string>
#include <vector>

#include "CookCommandLine.h"
#include "CookReport.h"
#include "graph_runtime/Graph.h"
#include "graph_runtime/NodeRegistry.h"
#include "graph_runtime/OutputPaths.h"

namespace skg {

enum CookExit { kCookOk = 0, kCookNodeFailed = 1, kCookInvalid = 2 };

// A graph ready to cook: loaded (a preset name resolved), overridden
// (--params, then --set), proxied, its sinks chosen (--only) and validated.
struct PreparedCook {
  Graph graph;
  std::vector<std::string> sinks;
  std::set<std::string> used;  // the sinks and everything upstream of them
  OutputPolicy outputs;
};
// Throws GraphError naming what is wrong; fills provenance's graph and overrides.
PreparedCook prepareCook(const CookCommandLine& cl, const NodeRegistry& registry, CookProvenance& provenance, std::ostream& err);

// Loads, overrides, validates and cooks the graph; prints progress to `out`
// and problems to `err`; writes the report. Returns the process exit code.
int runCook(const CookCommandLine& cl, const NodeRegistry& registry, std::ostream& out, std::ostream& err);
// Writes `report` to --report (nothing when none was asked for). False, with
// the reason on `err`, when it cannot be written: a pipeline that asked for a
// report must not take a cook without one as done.
bool writeReport(const CookCommandLine& cl, nlohmann::json report, std::ostream& err);
// A command line that does not parse: writes its --report (when it names one)
// with the message and the provenance, and returns kCookInvalid.
int reportInvalidCommandLine(const std::vector<std::string>& args, const std::string& message, std::ostream& err);

}  // namespace skg
