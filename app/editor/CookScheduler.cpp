#include "CookScheduler.h"

#include "EditorModel.h"
#include "graph_runtime/Proxy.h"

namespace skg {

CookScheduler::CookScheduler(EditorModel& model, std::size_t cacheBytes, QObject* parent)
    : QObject(parent), model_(model), cache_(cacheBytes), evaluator_(cache_, nullptr, &board_) {
  // Statuses are written by TBB workers; the node badges are updated on the UI thread.
  board_.setListener([this](const std::string& node, const NodeStatus&) {
    mailbox_.post([this, node] { Q_EMIT statusChanged(node); });
  });
  connect(&model_, &EditorModel::dirtied, this, &CookScheduler::onDirtied);
  connect(&model_, &EditorModel::graphReset, this, [this] {
    {
      std::lock_guard lock(mutex_);
      if (runningCancel_) runningCancel_->cancel();
    }
    results_.clear();
    settled_.clear();
    proxies_.clear();
    dirtiedAt_.clear();
    board_.markDirty([this] {
      std::set<std::string> all;
      for (const auto& [id, n] : model_.graph().nodes()) all.insert(id);
      return all;
    }());
    needCook_ = true;
    debounce_.start();
  });
  // Coalesces a burst of edits (a slider drag) into one cook.
  debounce_.setSingleShot(true);
  debounce_.setInterval(15);
  connect(&debounce_, &QTimer::timeout, this, &CookScheduler::startIfNeeded);
  worker_ = std::thread([this] { workerLoop(); });
}

CookScheduler::~CookScheduler() {
  {
    std::lock_guard lock(mutex_);
    quit_ = true;
    if (runningCancel_) runningCancel_->cancel();
    pending_.reset();
  }
  wake_.notify_all();
  worker_.join();
  board_.setListener({});
}

void CookScheduler::setWanted(const std::string& consumer, int stage, std::vector<std::string> nodes) {
  auto& slot = wanted_[consumer][stage];
  if (slot == nodes) return;
  slot = std::move(nodes);
  needCook_ = true;
  debounce_.start();
}

CachedResultPtr CookScheduler::result(const std::string& node) const {
  auto it = results_.find(node);
  return it == results_.end() ? nullptr : it->second;
}

bool CookScheduler::busy() const {
  std::lock_guard lock(mutex_);
  return running_ || pending_ || needCook_ || undelivered_ > 0;
}

void CookScheduler::onDirtied(const std::set<std::string>& ids) {
  board_.markDirty(ids);
  for (const auto& id : ids) {
    dirtiedAt_[id] = model_.generation();
    results_.erase(id);
    settled_.erase(id);
    proxies_.erase(id);
  }
  {
    std::lock_guard lock(mutex_);
    for (const auto& id : ids)
      if (runningVisits_.count(id)) {
        if (runningCancel_) runningCancel_->cancel();
        break;
      }
  }
  needCook_ = true;
  debounce_.start();
}

void CookScheduler::startIfNeeded() {
  if (!needCook_) return;
  needCook_ = false;
  const Graph& g = model_.graph();
  auto job = std::make_unique<Job>();
  std::map<int, std::vector<std::string>> stages;
  std::size_t firstLater = 0;  // index in job->stages of the first stage after stage 0
  for (const auto& [consumer, byStage] : wanted_)
    for (const auto& [stage, nodes] : byStage)
      for (const auto& n : nodes)
        if (g.hasNode(n) && g.validate(g.upstream({n})).empty()) stages[stage].push_back(n);
  for (auto& [stage, nodes] : stages) {
    std::sort(nodes.begin(), nodes.end());
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
    std::erase_if(nodes, [&](const std::string& n) { return settled_.count(n) != 0; });  // already current (or failed)
    if (nodes.empty()) continue;
    const auto up = g.upstream(nodes);
    job->visits.insert(up.begin(), up.end());
    job->stages.push_back({std::move(nodes), false});
    if (stage == 0) firstLater = 1;
  }
  // Proxies of every stage after stage 0 (the head: cheap), in stage order and
  // each delivered as soon as it is cooked, before any of them at full
  // resolution: the preview's proxy face map does not wait for the
  // thumbnails' proxies.
  if (proxyEnabled_ && job->stages.size() > firstLater) {
    std::vector<Stage> proxies;
    for (std::size_t i = firstLater; i < job->stages.size(); ++i) {
      Stage proxy{{}, true};
      for (const auto& n : job->stages[i].nodes)
        if (!results_.count(n)) proxy.nodes.push_back(n);
      if (!proxy.nodes.empty()) proxies.push_back(std::move(proxy));
    }
    if (!proxies.empty()) {
      job->proxySnapshot = std::make_unique<Graph>(proxyGraph(g, kProxyScale));
      job->stages.insert(job->stages.begin() + std::ptrdiff_t(firstLater), std::make_move_iterator(proxies.begin()),
                         std::make_move_iterator(proxies.end()));
    }
  }
  if (job->stages.empty()) {
    if (!busy()) Q_EMIT idle();
    return;
  }
  job->snapshot = std::make_unique<Graph>(g);
  job->generation = model_.generation();
  job->cancel = std::make_shared<CancelToken>();
  ++cooksStarted_;
  {
    std::lock_guard lock(mutex_);
    pending_ = std::move(job);
  }
  wake_.notify_all();
}

void CookScheduler::workerLoop() {
  for (;;) {
    std::unique_ptr<Job> job;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return quit_ || pending_; });
      if (quit_) return;
      job = std::move(pending_);
      running_ = true;
      runningVisits_ = job->visits;
      runningCancel_ = job->cancel;
    }
    for (const auto& stage : job->stages) {
      if (job->cancel->cancelled()) break;
      CookOptions options;
      options.cancel = job->cancel;
      CookResult r;
      try {
        r = evaluator_.cook(stage.proxy ? *job->proxySnapshot : *job->snapshot, stage.nodes, options);
      } catch (const std::exception&) {
        break;  // a target vanished between snapshot and cook: the next job has the new graph
      }
      if (r.cancelled) break;
      const std::uint64_t generation = job->generation;
      {
        std::lock_guard lock(mutex_);
        ++undelivered_;
      }
      mailbox_.post([this, generation, stage, results = r.results, computed = r.computed] {
        deliver(generation, stage, results, computed);
      });
    }
    {
      std::lock_guard lock(mutex_);
      running_ = false;
      runningVisits_.clear();
      runningCancel_.reset();
    }
    mailbox_.post([this] {
      if (!busy()) Q_EMIT idle();
    });
  }
}

void CookScheduler::deliver(std::uint64_t generation, const Stage& stage, std::map<std::string, CachedResultPtr> results,
                            int computed) {
  {
    std::lock_guard lock(mutex_);
    --undelivered_;
  }
  computedTotal_ += computed;
  if (!stage.proxy)
    for (const auto& node : stage.nodes) {
      auto it = dirtiedAt_.find(node);
      if (it == dirtiedAt_.end() || it->second <= generation) settled_.insert(node);
    }
  for (auto& [node, result] : results) {
    auto it = dirtiedAt_.find(node);
    if (it != dirtiedAt_.end() && it->second > generation) continue;  // edited since this snapshot
    if (!model_.graph().hasNode(node)) continue;
    if (stage.proxy && results_.count(node) && !proxies_.count(node)) continue;  // the full result came first
    results_[node] = std::move(result);
    if (stage.proxy) proxies_.insert(node);
    else proxies_.erase(node);
    Q_EMIT resultReady(node);
  }
}

}  // namespace skg
