#include "NodeStatus.h"

namespace skg {

std::string_view nodeStateName(NodeState s) {
  switch (s) {
    case NodeState::Dirty: return "dirty";
    case NodeState::Computing: return "computing";
    case NodeState::Clean: return "clean";
    case NodeState::Error: return "error";
  }
  return "?";
}

std::string_view resultSourceName(ResultSource s) {
  switch (s) {
    case ResultSource::None: return "none";
    case ResultSource::Computed: return "computed";
    case ResultSource::MemoryCache: return "memory";
    case ResultSource::DiskCache: return "disk";
    case ResultSource::UpToDate: return "up to date";
  }
  return "?";
}

NodeStatus StatusBoard::get(const std::string& node) const {
  std::lock_guard lock(mutex_);
  auto it = statuses_.find(node);
  return it == statuses_.end() ? NodeStatus{} : it->second;
}

std::map<std::string, NodeStatus> StatusBoard::all() const {
  std::lock_guard lock(mutex_);
  return statuses_;
}

void StatusBoard::set(const std::string& node, NodeStatus status) {
  {
    std::lock_guard lock(mutex_);
    statuses_[node] = status;
  }
  emit(node, status);
}

void StatusBoard::setProgress(const std::string& node, double progress) {
  NodeStatus copy;
  {
    std::lock_guard lock(mutex_);
    NodeStatus& s = statuses_[node];
    s.progress = progress;
    copy = s;
  }
  emit(node, copy);
}

void StatusBoard::markDirty(const std::set<std::string>& nodes) {
  std::vector<std::pair<std::string, NodeStatus>> changed;
  {
    std::lock_guard lock(mutex_);
    for (const auto& n : nodes) {
      NodeStatus& s = statuses_[n];
      s.state = NodeState::Dirty;
      s.progress = 0.0;
      s.message.clear();
      s.source = ResultSource::None;
      changed.emplace_back(n, s);
    }
  }
  for (const auto& [n, s] : changed) emit(n, s);
}

void StatusBoard::remove(const std::string& node) {
  std::lock_guard lock(mutex_);
  statuses_.erase(node);
}

void StatusBoard::setListener(Listener l) {
  std::lock_guard lock(mutex_);
  listener_ = std::move(l);
}

void StatusBoard::emit(const std::string& node, const NodeStatus& s) const {
  Listener l;
  {
    std::lock_guard lock(mutex_);
    l = listener_;
  }
  if (l) l(node, s);
}

}  // namespace skg
