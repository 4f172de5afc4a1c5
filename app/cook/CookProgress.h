#pragma once
// Progress of long nodes while skingraph-cook runs. A ticker thread reads the
// runtime's StatusBoard, where every computing node's kernel reports its
// fraction through ComputeContext::progress(), and prints:
//   - text (the default): at every tick, one line per node still computing,
//     with its percent, elapsed time and an estimate of the time left. The
//     default tick is 2 s, so a log always moves at least that often;
//   - json (--progress json): one JSON object a line for wrappers and farm
//     UIs: {"event":"progress","node":...,"fraction":...,"elapsed":...,
//     "eta":...} at every tick, and {"event":"done","node":...,"status":...,
//     "seconds":...} as each node finishes.
//   - live (text on a terminal): one line per node computing, rewritten in
//     place every 0.2 s (percent, elapsed, time left); the per-node lines
//     and the summary scroll above it.
// The per-node "[3/48] node type computed 1.2 s" lines stay as they are.

#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <ostream>
#include <string>
#include <thread>

#include "graph_runtime/NodeStatus.h"

namespace skg {

enum class ProgressFormat { Text, Live, Json, None };

class CookProgress {
public:
  // Becomes `board`'s listener (to time each node from its start).
  CookProgress(StatusBoard& board, std::ostream& out, std::mutex& outMutex, ProgressFormat format, double intervalSeconds);
  ~CookProgress();  // stops the ticker and the listening
  CookProgress(const CookProgress&) = delete;
  CookProgress& operator=(const CookProgress&) = delete;

  // Stops the ticker and the listening (the destructor does it too): after
  // it, nothing more is printed.
  void stop();
  // A node reached its final state (called from the cook's onNodeDone).
  void nodeDone(const std::string& node, const NodeStatus& status);
  // Live format: erases the live lines so that a line can be printed in
  // their place (they are redrawn at the next tick). Call with the output
  // mutex held; a no-op in the other formats.
  void clearLive();

private:
  void run();
  void tick();

  StatusBoard& board_;
  std::ostream& out_;
  std::mutex& outMutex_;  // shared with the per-node lines
  ProgressFormat format_;
  std::chrono::duration<double> interval_;
  std::map<std::string, std::chrono::steady_clock::time_point> started_;  // computing nodes, since when
  int liveLines_ = 0;  // live lines on screen (guarded by outMutex_)
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread ticker_;
};

}  // namespace skg
