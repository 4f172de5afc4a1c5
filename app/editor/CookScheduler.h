#pragma once
// Runs the editor's cooks off the UI thread. Views say what they want to see
// (the 3D preview's inputs, the 2D viewer's node, the thumbnails) as ordered
// stages; after every edit the scheduler cancels the in-flight cook if the
// edit touched a node it visits, and cooks the wanted nodes again from a
// snapshot of the graph. Unchanged nodes come back from the runtime's cache at
// once, so only what an edit affects recomputes. Results and statuses are
// delivered on the UI thread; a result older than the last edit of its node
// is dropped.
//
// Stages after the first are cooked twice: first as proxies (the graph with
// every resolution parameter at a quarter, graph_runtime/Proxy.h), one proxy
// stage per stage in order, then at full resolution. A proxy result stands
// in until the full one replaces it.

#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <QObject>
#include <QTimer>

#include "ThreadMailbox.h"
#include "graph_runtime/Evaluator.h"

namespace skg {

class EditorModel;

class CookScheduler : public QObject {
  Q_OBJECT
public:
  CookScheduler(EditorModel& model, std::size_t cacheBytes, QObject* parent = nullptr);
  ~CookScheduler() override;

  // What a consumer wants, in priority order: stage 0 is cooked first and
  // delivered before stage 1 starts. Setting it schedules a cook.
  void setWanted(const std::string& consumer, int stage, std::vector<std::string> nodes);

  // The latest delivered result of a node (null while none is current).
  CachedResultPtr result(const std::string& node) const;
  // True while the node's result is a proxy (reduced resolution) waiting for the full one.
  bool isProxy(const std::string& node) const { return proxies_.count(node) != 0; }
  static constexpr double kProxyScale = 0.25;
  void setProxyEnabled(bool on) { proxyEnabled_ = on; }
  NodeStatus status(const std::string& node) const { return board_.get(node); }
  bool busy() const;
  MemoryCache& cache() { return cache_; }
  int cooksStarted() const { return cooksStarted_; }
  // Kernels run since the scheduler started (what "recomputes nothing" is checked with).
  int computedTotal() const { return computedTotal_; }

Q_SIGNALS:
  void resultReady(const std::string& node);
  void statusChanged(const std::string& node);
  void idle();

private:
  struct Stage {
    std::vector<std::string> nodes;
    bool proxy = false;
  };
  struct Job {
    std::unique_ptr<Graph> snapshot, proxySnapshot;
    std::vector<Stage> stages;
    std::set<std::string> visits;
    std::uint64_t generation = 0;
    std::shared_ptr<CancelToken> cancel;
  };
  void onDirtied(const std::set<std::string>& ids);
  void startIfNeeded();
  void workerLoop();
  void deliver(std::uint64_t generation, const Stage& stage, std::map<std::string, CachedResultPtr> results,
               int computed);

  EditorModel& model_;
  ThreadMailbox mailbox_{this};  // worker -> UI thread (results, statuses, idle)
  MemoryCache cache_;
  StatusBoard board_;
  Evaluator evaluator_;
  QTimer debounce_;
  std::map<std::string, std::map<int, std::vector<std::string>>> wanted_;  // consumer -> stage -> nodes
  std::map<std::string, CachedResultPtr> results_;
  std::set<std::string> settled_;  // cooked (clean or failed) since their last edit
  std::set<std::string> proxies_;  // nodes whose delivered result is a proxy
  bool proxyEnabled_ = true;
  std::map<std::string, std::uint64_t> dirtiedAt_;  // node -> generation of the last edit that dirtied it
  bool needCook_ = false;
  int cooksStarted_ = 0, computedTotal_ = 0;

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::unique_ptr<Job> pending_;  // the next job, taken by the worker
  std::set<std::string> runningVisits_;
  std::shared_ptr<CancelToken> runningCancel_;
  bool running_ = false, quit_ = false;
  int undelivered_ = 0;  // results posted to the UI thread, not yet delivered
  std::thread worker_;
};

}  // namespace skg
