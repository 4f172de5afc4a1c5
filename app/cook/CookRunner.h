#pragma once
#include <iosfwd>

#include "CookCommandLine.h"
#include "graph_runtime/NodeRegistry.h"

namespace skg {

enum CookExit { kCookOk = 0, kCookNodeFailed = 1, kCookInvalid = 2 };

// Loads, overrides, validates and cooks the graph; prints progress to `out`
// and problems to `err`; writes the report. Returns the process exit code.
int runCook(const CookCommandLine& cl, const NodeRegistry& registry, std::ostream& out, std::ostream& err);

}  // namespace skg
