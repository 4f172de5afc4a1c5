#pragma once
// Pull evaluation of a graph: hashes, cache lookups, parallel computation.
// Runtime.h states the contract this implements.

#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ComputeContext.h"
#include "DiskCache.h"
#include "Graph.h"
#include "MemoryCache.h"
#include "NodeHash.h"
#include "NodeStatus.h"

namespace skg {

struct CookOptions {
  int threads = 0;                       // worker threads; 0 = all cores
  // Where sinks write (OutputPaths.h): relative Write paths go into
  // outputs.root (empty: the working folder) and may not leave it unless
  // outputs.allowOutside, the user's choice, never a graph's.
  OutputPolicy outputs;
  std::shared_ptr<CancelToken> cancel;   // optional; cancel() stops the cook promptly
  CostLimits limits;                     // per node (CostLimits.h): estimates beyond them fail the node
  // With a disk cache: a sink whose files still hold what its hash would write
  // (SinkLedger.h) is not cooked again, and nothing upstream of it is needed.
  bool skipUpToDateSinks = false;
  FingerprintMode fingerprint = FingerprintMode::Stat;  // how read files enter hashes (NodeHash.h)
  // Called once before any node runs with the number of nodes this cook will
  // visit (cached and up-to-date ones stop the walk upstream).
  std::function<void(std::size_t visited)> onPlanned;
  // Called on a worker thread as each node reaches a final state in this cook.
  std::function<void(const std::string& node, const NodeStatus&)> onNodeDone;
};

struct CookResult {
  // Every node the cook visited (the requested ones and all upstream of them).
  std::map<std::string, NodeStatus> nodes;
  // Outputs of the requested nodes that ended clean, by output port order.
  std::map<std::string, CachedResultPtr> results;
  bool ok = false;         // every requested node ended clean
  bool cancelled = false;
  int computed = 0;        // kernels run
  int fromCache = 0;       // results served from the memory or disk cache
  int upToDate = 0;        // sinks whose files were already written (skipUpToDateSinks)
  double seconds = 0.0;
};

class Evaluator {
public:
  // The caches outlive the evaluator; disk and board are optional.
  explicit Evaluator(MemoryCache& cache, DiskCache* disk = nullptr, StatusBoard* board = nullptr)
      : cache_(cache), disk_(disk), board_(board) {}

  // Brings the requested nodes up to date and returns their outputs. The graph
  // must not be edited while a cook reads it (copy it for background cooks).
  // Unknown target ids throw GraphError; everything else is reported per node.
  CookResult cook(const Graph& graph, const std::vector<std::string>& targets, const CookOptions& options = {});

  // The identity of a node's outputs for the graph as it is (files included).
  // `outputRoot`: where relative Write paths go (CookOptions::outputs.root).
  Hash128 hashOf(const Graph& graph, const std::string& node, FingerprintMode mode = FingerprintMode::Stat,
                 const std::filesystem::path& outputRoot = {}) const;

private:
  MemoryCache& cache_;
  DiskCache* disk_;
  StatusBoard* board_;
};

// Convenience for tests and tools: cook one node and return one of its outputs.
// Throws std::runtime_error with the node's message when it did not end clean.
ValuePtr pullOutput(Evaluator& evaluator, const Graph& graph, const std::string& node, const std::string& port,
                    const CookOptions& options = {});

}  // namespace skg
