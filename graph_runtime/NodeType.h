#pragma once
// Node types: what a node declares (ports, parameters, docs) and the kernel
// that computes it. See Runtime.h for the contract a kernel must keep.

#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "Parameter.h"
#include "Value.h"

namespace skg {

class ComputeContext;
class Hasher;

struct InputPortSpec {
  std::string name;
  std::vector<ValueType> accepts;  // one or more accepted value types
  bool required = true;
  // A multi-input takes any number of links, each under a distinct key (e.g. a
  // region name); kernels read them with ComputeContext::multiInput().
  bool multi = false;
  std::string doc;
};

struct OutputPortSpec {
  std::string name;
  ValueType type;
  std::string doc;
};

// The computation behind a node type. Kernels are stateless and shared by all
// nodes of their type, and may run on several threads at once.
class NodeKernel {
public:
  virtual ~NodeKernel() = default;
  // Pure: reads only ctx's parameters, inputs and declared files; writes only
  // ctx's outputs (and, for sinks, the files named by Write parameters).
  virtual void compute(ComputeContext& ctx) const = 0;
};

// Upgrades a node's parameters (JSON, as stored in a graph file) written by an
// older version of its type, one version step at a time: fromVersion -> +1.
using ParamUpgrader = std::function<void(nlohmann::json& params, int fromVersion)>;

struct NodeTypeInfo {
  std::string name;      // unique, e.g. "PhotometricStereo"
  int version = 1;       // bump when outputs for the same parameters change
  std::string category;  // "Input", "Capture", "Synthesis", ...
  std::string doc;       // one line
  std::vector<InputPortSpec> inputs;
  std::vector<OutputPortSpec> outputs;
  std::vector<ParamSpec> params;
  // Sinks write files; they are what `skingraph-cook` cooks, and their results
  // are never served from a cache (the files may have been removed since).
  bool sink = false;
  // Expensive: its time grows with the output size (synthesis, splines,
  // renders). A farm cook gives it a job of its own (app/dispatch/FarmPlan.h).
  bool farmJob = false;
  // Each output is the input of the same index and no kernel runs: the
  // boundary a flattened graph instance leaves in its place (GraphInstance.h).
  // Such a node is always evaluated as bypassed.
  bool forwardsInputs = false;
  ParamUpgrader upgradeParams;  // may be empty when version == 1
  // Inputs older versions of the type had and this one has not: links into
  // them in a graph file are dropped on load (the type's doc says why), so
  // old graphs still open.
  std::vector<std::string> retiredInputs;
  std::shared_ptr<const NodeKernel> kernel;

  const InputPortSpec* findInput(const std::string& port) const;
  const OutputPortSpec* findOutput(const std::string& port) const;
  const ParamSpec* findParam(const std::string& param) const;
  nlohmann::json describe() const;
};

// Adapts a lambda into a kernel, for small nodes and tests.
class FunctionKernel final : public NodeKernel {
public:
  explicit FunctionKernel(std::function<void(ComputeContext&)> fn) : fn_(std::move(fn)) {}
  void compute(ComputeContext& ctx) const override { fn_(ctx); }

private:
  std::function<void(ComputeContext&)> fn_;
};

}  // namespace skg
