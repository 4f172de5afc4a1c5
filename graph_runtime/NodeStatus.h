#pragma once
// What each node is doing, for the cook report and the editor's badges.

#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "Hash.h"

namespace skg {

enum class NodeState {
  Dirty,      // its result is not known for the graph as it is now
  Computing,  // a worker is computing it; see progress
  Clean,      // its result is in a cache (or was just delivered)
  Error,      // its computation failed, or an input it needs failed; see message
};

// UpToDate: a sink whose files already held what it would write (SinkLedger.h).
enum class ResultSource { None, Computed, MemoryCache, DiskCache, UpToDate };

std::string_view nodeStateName(NodeState s);
std::string_view resultSourceName(ResultSource s);

struct NodeStatus {
  NodeState state = NodeState::Dirty;
  double progress = 0.0;  // 0..1 while computing
  std::string message;    // error text, or why it is dirty after a cancel
  double seconds = 0.0;   // wall time of its last computation
  ResultSource source = ResultSource::None;
  std::vector<std::string> filesWritten;
  nlohmann::json report;  // what a measuring node reported (TextureStats...), else null
  Hash128 hash;
};

// Thread-safe table of node statuses. Workers write, the UI reads; the
// listener is called on the writing thread (the editor posts it to its own).
class StatusBoard {
public:
  using Listener = std::function<void(const std::string& node, const NodeStatus&)>;

  NodeStatus get(const std::string& node) const;
  std::map<std::string, NodeStatus> all() const;
  void set(const std::string& node, NodeStatus status);
  void setProgress(const std::string& node, double progress);
  void markDirty(const std::set<std::string>& nodes);
  void remove(const std::string& node);
  void setListener(Listener l);

private:
  void emit(const std::string& node, const NodeStatus& s) const;
  mutable std::mutex mutex_;
  std::map<std::string, NodeStatus> statuses_;
  Listener listener_;
};

}  // namespace skg
