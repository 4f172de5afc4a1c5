#pragma once
#include <iosfwd>
#include <string>
#include <vector>

#include "CookCommandLine.h"
#include "graph_runtime/NodeRegistry.h"

namespace skg {

enum CookExit { kCookOk = 0, kCookNodeFailed = 1, kCookInvalid = 2 };

// Loads, overrides, validates and cooks the graph; prints progress to `out`
// and problems to `err`; writes the report. Returns the process exit code.
int runCook(const CookCommandLine& cl, const NodeRegistry& registry, std::ostream& out, std::ostream& err);
// A command line that does not parse: writes its --report (when it names one)
// with the message and the provenance, and returns kCookInvalid.
int reportInvalidCommandLine(const std::vector<std::string>& args, const std::string& message, std::ostream& err);

}  // namespace skg
