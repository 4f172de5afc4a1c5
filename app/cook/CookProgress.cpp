#include "CookProgress.h"

#include <algorithm>
#include <iomanip>
#include <sstream>

#include <nlohmann/json.hpp>

#include "CookReport.h"

namespace skg {
namespace {

std::string seconds(double s) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(1) << s << " s";
  return o.str();
}

}  // namespace

CookProgress::CookProgress(StatusBoard& board, std::ostream& out, std::mutex& outMutex, ProgressFormat format,
                           double intervalSeconds)
    : board_(board), out_(out), outMutex_(outMutex), format_(format),
      interval_(format == ProgressFormat::Live ? std::min(intervalSeconds, 0.2) : intervalSeconds) {
  if (format_ == ProgressFormat::None) return;
  board_.setListener([this](const std::string& node, const NodeStatus& s) {
    std::lock_guard lock(mutex_);
    if (s.state == NodeState::Computing) started_.emplace(node, std::chrono::steady_clock::now());
    else started_.erase(node);
  });
  ticker_ = std::thread([this] { run(); });
}

CookProgress::~CookProgress() { stop(); }

void CookProgress::stop() {
  if (format_ != ProgressFormat::None) board_.setListener({});
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (ticker_.joinable()) ticker_.join();
  std::lock_guard lock(outMutex_);
  clearLive();
  out_ << std::flush;
}

void CookProgress::clearLive() {
  // Up one line and erase it, for each live line drawn.
  for (; liveLines_ > 0; --liveLines_) out_ << "\033[A\r\033[K";
}

void CookProgress::run() {
  std::unique_lock lock(mutex_);
  while (!wake_.wait_for(lock, interval_, [this] { return stop_; })) {
    lock.unlock();
    tick();
    lock.lock();
  }
}

void CookProgress::tick() {
  const auto now = std::chrono::steady_clock::now();
  std::map<std::string, NodeStatus> computing;
  for (auto& [id, s] : board_.all())
    if (s.state == NodeState::Computing) computing.emplace(id, std::move(s));
  std::ostringstream lines;
  int count = 0;
  {
    std::lock_guard lock(mutex_);
    for (const auto& [id, s] : computing) {
      const auto start = started_.emplace(id, now).first->second;
      const double elapsed = std::chrono::duration<double>(now - start).count();
      const double f = std::clamp(s.progress, 0.0, 1.0);
      const bool known = f > 0.01;  // too early for an estimate below 1 %
      const double eta = known ? elapsed * (1.0 - f) / f : 0.0;
      if (format_ == ProgressFormat::Json) {
        lines << nlohmann::json{{"event", "progress"},
                                {"node", id},
                                {"fraction", f},
                                {"elapsed", elapsed},
                                {"eta", known ? nlohmann::json(eta) : nlohmann::json(nullptr)}}
                     .dump()
              << "\n";
      } else {
        // A kernel that reports no fraction is shown as running, with its time.
        ++count;
        lines << "  ... " << id << " " << (known ? std::to_string(static_cast<int>(f * 100.0)) + "%" : std::string("running")) << ", "
              << seconds(elapsed) << (known ? ", about " + seconds(eta) + " left" : std::string()) << "\n";
      }
    }
  }
  std::lock_guard lock(outMutex_);
  if (format_ == ProgressFormat::Live) {
    clearLive();
    liveLines_ = count;
  }
  if (lines.tellp() <= 0) return;
  out_ << lines.str() << std::flush;
}

void CookProgress::nodeDone(const std::string& node, const NodeStatus& status) {
  {
    std::lock_guard lock(mutex_);
    started_.erase(node);
  }
  if (format_ != ProgressFormat::Json) return;
  const std::string line =
      nlohmann::json{{"event", "done"}, {"node", node}, {"status", reportStatusOf(status)}, {"seconds", status.seconds}}.dump();
  std::lock_guard lock(outMutex_);
  out_ << line << "\n" << std::flush;
}

}  // namespace skg
