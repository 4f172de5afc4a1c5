#include "CookSignals.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>

#include "graph_runtime/TemporaryRegistry.h"

namespace skg {
namespace {

// What the handler may touch: lock-free atomics and a plain pointer that is
// set before the handlers are installed and cleared after they are removed.
std::atomic<int> receivedSignal{0};
CancelToken* activeToken = nullptr;
struct sigaction previousInt, previousTerm;

void onSignal(int sig) {
  int expected = 0;
  if (receivedSignal.compare_exchange_strong(expected, sig)) {
    if (activeToken) activeToken->cancel();
    return;
  }
  removeOpenTemporaries();
  ::_exit(128 + receivedSignal.load());
}

}  // namespace

CookSignalGuard::CookSignalGuard(std::shared_ptr<CancelToken> cancel) : cancel_(std::move(cancel)) {
  static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free);
  receivedSignal.store(0);
  activeToken = cancel_.get();
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  ::sigaction(SIGINT, &sa, &previousInt);
  ::sigaction(SIGTERM, &sa, &previousTerm);
}

CookSignalGuard::~CookSignalGuard() {
  ::sigaction(SIGINT, &previousInt, nullptr);
  ::sigaction(SIGTERM, &previousTerm, nullptr);
  activeToken = nullptr;
}

int CookSignalGuard::received() const { return receivedSignal.load(); }

}  // namespace skg
