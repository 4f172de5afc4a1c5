#pragma once
// Exception types of the runtime. Every message names what is wrong and where
// (node id, port, parameter or file), because it is shown to users verbatim.

#include <stdexcept>
#include <string>

namespace skg {

// The graph, a graph file or an edit is invalid (unknown type, bad link, cycle,
// malformed JSON...). skingraph-cook maps this to exit code 2.
class GraphError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

// A parameter value was refused (wrong type, out of range, unknown name).
class ParamError : public GraphError {
public:
  using GraphError::GraphError;
};

// Thrown by ComputeContext::checkCancelled() when a cook is cancelled; the
// evaluator catches it and reports the node as cancelled, not failed.
class CancelledError : public std::runtime_error {
public:
  CancelledError() : std::runtime_error("cancelled") {}
};

}  // namespace skg
