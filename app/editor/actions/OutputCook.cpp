#include "OutputCook.h"

#include <atomic>
#include <set>

#include "graph_runtime/OutputPaths.h"

namespace skg {

QString OutputCookSummary::text() const {
  QString t;
  if (cancelled) t += "Cancelled. ";
  t += QString("%1 of %2 nodes cooked in %3 s; %4 file(s) written").arg(nodesCooked).arg(nodesTotal).arg(seconds, 0, 'f', 1).arg(filesWritten.size());
  t += filesWritten.empty() ? "." : ":";
  for (const auto& f : filesWritten) t += "\n  " + QString::fromStdString(f);
  if (!failures.empty()) {
    t += QString("\n%1 failed:").arg(failures.size());
    for (const auto& f : failures) t += "\n  " + QString::fromStdString(f);
  }
  return t;
}

OutputCook::OutputCook(MemoryCache& cache, QObject* parent) : QObject(parent), cache_(cache) {}

OutputCook::~OutputCook() {
  cancel();
  if (worker_.joinable()) worker_.join();
}

void OutputCook::cancel() {
  if (cancel_) cancel_->cancel();
}

std::string OutputCook::start(std::unique_ptr<Graph> snapshot, std::vector<std::string> targets, OutputPolicy outputs) {
  if (running_) return "a cook of outputs is already running";
  if (targets.empty()) return "the graph has no outputs to cook (no SaveImage, SaveMesh or other sink)";
  const std::vector<std::string> problems = outputPathProblems(*snapshot, {targets.begin(), targets.end()}, outputs);
  if (!problems.empty()) {
    std::string why;
    for (const auto& p : problems) why += (why.empty() ? "" : "\n") + p;
    return why;
  }
  if (worker_.joinable()) worker_.join();
  const int total = static_cast<int>(snapshot->upstream(targets).size());  // the nodes the cook visits
  running_ = true;
  summary_ = {};
  cancel_ = std::make_shared<CancelToken>();
  worker_ = std::thread([this, graph = std::move(snapshot), targets = std::move(targets), outputs, cancel = cancel_, total] {
    Evaluator evaluator(cache_);
    CookOptions options;
    options.outputs = outputs;
    options.cancel = cancel;
    auto done = std::make_shared<std::atomic<int>>(0);
    // Nodes are counted as they finish, served from the cache or computed.
    options.onNodeDone = [this, done, total](const std::string& node, const NodeStatus&) {
      const int n = ++*done;
      mailbox_.post([this, n, total, node = QString::fromStdString(node)] { Q_EMIT progress(n, total, node); });
    };
    OutputCookSummary s;
    try {
      const CookResult r = evaluator.cook(*graph, targets, options);
      s.cancelled = r.cancelled;
      s.seconds = r.seconds;
      s.nodesTotal = static_cast<int>(r.nodes.size());
      const std::set<std::string> wanted(targets.begin(), targets.end());
      for (const auto& [id, status] : r.nodes) {
        if (status.state == NodeState::Clean) ++s.nodesCooked;
        for (const auto& f : status.filesWritten) s.filesWritten.push_back(f);
        if (status.state == NodeState::Error) s.failures.push_back(id + ": " + status.message);
        else if (wanted.count(id) && status.state != NodeState::Clean && !r.cancelled) s.failures.push_back(id + ": not cooked");
      }
    } catch (const std::exception& e) {
      s.failures.push_back(e.what());
    }
    mailbox_.post([this, s] {
      summary_ = s;
      running_ = false;
      Q_EMIT finished();
    });
  });
  return {};
}

}  // namespace skg
