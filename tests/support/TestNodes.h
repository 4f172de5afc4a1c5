#pragma once
// Node types for runtime tests: tiny kernels with observable side channels
// (compute counters, latches) so tests can assert what the evaluator ran.

#include <atomic>
#include <map>
#include <mutex>
#include <string>

#include "graph_runtime/NodeRegistry.h"

namespace skg::test {

// Counts kernel invocations per node id (thread-safe).
class ComputeLog {
public:
  void record(const std::string& node);
  int count(const std::string& node) const;
  int total() const;
  void clear();

private:
  mutable std::mutex mutex_;
  std::map<std::string, int> counts_;
};

ComputeLog& computeLog();

// Registers:
//  Constant  (value: float, size: int)            -> out: Image filled with value
//  Add       (a, b: Image; offset: float)         -> out: a + b + offset
//  Scale     (in: Image; gain: float)             -> out: in * gain   [version 2: renamed factor->gain]
//  Fail      (in: Image optional; message)        -> throws
//  Slow      (in: Image; steps: int)              -> polls cancellation for `steps` x 10 ms
//  Rendezvous(in: Image; name)                    -> waits (<= 5 s) until another Rendezvous is running
//  MakeNormals()                                  -> out: NormalMap
//  Collect   (items: multi Image)                 -> out: Image, sum of items weighted by key order
//  Sink      (in: Image; path: write)             -> sink writing the mean to a text file
void registerTestNodes(NodeRegistry& registry);

// Waits until `count` Rendezvous kernels are inside compute at the same time.
void resetRendezvous();
int maxConcurrentRendezvous();

}  // namespace skg::test
