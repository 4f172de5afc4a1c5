#pragma once
// SIGINT and SIGTERM during a cook. The first one cancels the cook through the
// runtime's CancelToken: running kernels stop at their next progress() call,
// every AtomicFile removes its temporary on the way out, the report is written
// with the cancelled nodes, and skingraph-cook exits 128 + the signal (130,
// 143). A second signal while that is under way does not wait: it removes the
// open temporaries (async-signal-safe) and exits at once with the same code.

#include <memory>

#include "graph_runtime/ComputeContext.h"

namespace skg {

class CookSignalGuard {
public:
  explicit CookSignalGuard(std::shared_ptr<CancelToken> cancel);  // installs the handlers
  ~CookSignalGuard();                                              // restores the previous ones
  CookSignalGuard(const CookSignalGuard&) = delete;
  CookSignalGuard& operator=(const CookSignalGuard&) = delete;

  // The signal that arrived (SIGINT, SIGTERM) or 0.
  int received() const;

private:
  std::shared_ptr<CancelToken> cancel_;
};

}  // namespace skg
