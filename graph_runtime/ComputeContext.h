#pragma once
// What a kernel sees while it computes: its parameters, its inputs, where to
// put its outputs, and the cook's progress, cancellation and folders.

#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "CostLimits.h"
#include "Errors.h"
#include "Hash.h"
#include "NodeType.h"
#include "OutputPaths.h"
#include "Parameter.h"
#include "Value.h"

namespace skg {

// Shared by everything a cook runs; cancel() is safe from any thread.
class CancelToken {
public:
  void cancel() { flag_.store(true, std::memory_order_relaxed); }
  bool cancelled() const { return flag_.load(std::memory_order_relaxed); }

private:
  std::atomic<bool> flag_{false};
};

struct ResolvedInput {
  std::string port;
  std::string key;  // multi-inputs
  ValuePtr value;
  Hash128 hash;  // the value's content hash: its node's hash and output (Runtime.h, "Identity")
};

// Partial results: pieces of a computation that a later compute of the same
// node (after an edit elsewhere) can reuse, such as one region's share of a
// spline or one tile of a map. A kernel keys each piece by a content hash it
// derives from everything the piece depends on (inputHash() of the inputs
// it reads, the parameters it uses, its type's version), so a piece found is
// exactly the piece it would compute, and compute stays a pure function of
// its inputs. They share the memory cache's byte budget and LRU (a budget of
// 0, as in a one-shot skingraph-cook, keeps none) and never go to disk.
class PartialResults {
public:
  virtual ~PartialResults() = default;
  virtual ValuePtr find(const Hash128& key) = 0;
  virtual void store(const Hash128& key, ValuePtr value) = 0;
  // Whether stored pieces are kept at all (a kernel that would hold pieces
  // only to store them takes a leaner path when they are not).
  virtual bool keeps() const = 0;
};

class ComputeContext {
public:
  ComputeContext(const std::string& nodeId, const NodeTypeInfo& type, const ParamSet& params,
                 std::vector<ResolvedInput> inputs, const CancelToken* cancel,
                 std::function<void(double)> onProgress, std::filesystem::path baseDir,
                 OutputPolicy outputs);

  const std::string& nodeId() const { return nodeId_; }
  const NodeTypeInfo& type() const { return type_; }
  const ParamSet& params() const { return params_; }

  // The value on a single input; nullptr when an optional input is unlinked.
  ValuePtr inputValue(const std::string& port) const;
  // Typed access; throws std::runtime_error naming the port when the input is missing.
  template <class T>
  std::shared_ptr<const T> input(const std::string& port) const {
    auto v = std::dynamic_pointer_cast<const T>(inputValue(port));
    if (!v) throw std::runtime_error("input '" + port + "' has no value of the expected type");
    return v;
  }
  template <class T>
  std::shared_ptr<const T> optionalInput(const std::string& port) const {
    return std::dynamic_pointer_cast<const T>(inputValue(port));
  }
  // All entries of a multi-input, sorted by key.
  std::vector<std::pair<std::string, ValuePtr>> multiInput(const std::string& port) const;
  // The content hash of the value on an input (a multi-input's entry by
  // key); throws std::logic_error when the input is unlinked.
  Hash128 inputHash(const std::string& port, const std::string& key = {}) const;

  // Partial results (above); without a store (a context made outside an
  // Evaluator) find() finds nothing and store() keeps nothing.
  void setPartialResults(PartialResults* partials) { partials_ = partials; }
  ValuePtr findPartial(const Hash128& key) const { return partials_ ? partials_->find(key) : nullptr; }
  void storePartial(const Hash128& key, ValuePtr value) const {
    if (partials_) partials_->store(key, std::move(value));
  }
  bool keepsPartials() const { return partials_ && partials_->keeps(); }

  // Throws std::logic_error (a node bug) when the port is unknown or the type is wrong.
  void setOutput(const std::string& port, ValuePtr value);
  const std::vector<ValuePtr>& outputs() const { return outputs_; }

  // Reports progress 0..1 and polls cancellation (throws CancelledError).
  void progress(double fraction);
  bool cancelled() const { return cancel_ && cancel_->cancelled(); }
  void checkCancelled() const {
    if (cancelled()) throw CancelledError();
  }

  // Relative paths in parameters resolve against the graph file's folder
  // (inputs) or the cook's output folder (outputs). Output paths must stay
  // inside the output folder (OutputPaths.h): one that leaves it throws
  // std::runtime_error, so the node fails rather than writing there.
  std::filesystem::path resolveInputPath(const std::string& path) const;
  std::filesystem::path resolveOutputPath(const std::string& path) const;
  // Whether files written should record date and host (--stamp); off by default.
  bool stampOutputs() const { return outputPolicy_.stamp; }
  void recordFileWritten(const std::filesystem::path& path) { filesWritten_.push_back(path.string()); }
  const std::vector<std::string>& filesWritten() const { return filesWritten_; }
  // Long or large computations call this before they start (CostLimits.h):
  // beyond the cook's limits it throws ResourceLimitError with the estimate,
  // the limit and what lowers the cost, and the node fails without starting.
  void checkCost(const CostEstimate& estimate) const;
  void setLimits(const CostLimits& limits) { limits_ = limits; }
  const CostLimits& limits() const { return limits_; }
  // A measurement for the cook report (skingraph-cook writes it under the node).
  void setReport(nlohmann::json report) { report_ = std::move(report); }
  const nlohmann::json& report() const { return report_; }

private:
  const std::string& nodeId_;
  const NodeTypeInfo& type_;
  const ParamSet& params_;
  std::vector<ResolvedInput> inputs_;
  std::vector<ValuePtr> outputs_;
  const CancelToken* cancel_;
  std::function<void(double)> onProgress_;
  std::filesystem::path baseDir_;
  OutputPolicy outputPolicy_;
  CostLimits limits_;
  PartialResults* partials_ = nullptr;
  std::vector<std::string> filesWritten_;
  nlohmann::json report_;
};

// Path resolution shared by the context and the hasher: absolute paths stay,
// relative ones join `base` (or stay relative to the working folder if empty).
std::filesystem::path resolveAgainst(const std::filesystem::path& base, const std::string& path);

}  // namespace skg
