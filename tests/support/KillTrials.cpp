#include "KillTrials.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <random>

#include "graph_runtime/AtomicFile.h"

namespace skg::test {

int temporariesIn(const std::filesystem::path& folder) {
  int n = 0;
  std::error_code ec;
  for (auto it = std::filesystem::directory_iterator(folder, ec); !ec && it != std::filesystem::directory_iterator(); it.increment(ec))
    n += isSkinGraphTemporaryName(it->path().filename().string());
  return n;
}

KillTrialCounts runKillTrials(int trials, const std::filesystem::path& folder,
                              const std::function<std::function<void()>()>& prepare,
                              const std::function<void(int)>& check, unsigned seed, int maxDelayMs) {
  KillTrialCounts counts;
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> delayUs(1000, maxDelayMs * 1000);
  for (int trial = 0; trial < trials; ++trial) {
    int ready[2];
    if (::pipe(ready) != 0) return counts;
    const pid_t child = ::fork();
    if (child < 0) return counts;
    if (child == 0) {
      ::close(ready[0]);
      const std::function<void()> write = prepare();
      const char byte = 1;
      if (::write(ready[1], &byte, 1) != 1) ::_exit(3);
      for (;;) write();
    }
    ::close(ready[1]);
    char byte = 0;
    const bool started = ::read(ready[0], &byte, 1) == 1;
    ::close(ready[0]);
    if (started && trial % 2 == 0) ::usleep(static_cast<useconds_t>(delayUs(rng)));
    if (started && trial % 2 == 1) {
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
      while (temporariesIn(folder) == 0 && std::chrono::steady_clock::now() < deadline) {
      }
    }
    ::kill(child, SIGKILL);
    int status = 0;
    ::waitpid(child, &status, 0);
    ++counts.trials;
    counts.killedMidWrite += temporariesIn(folder) > 0;
    check(trial);
    sweepStaleTemporaries(folder);  // the killed child's PID is gone: its temporary is stale
    counts.leftAfterSweep += temporariesIn(folder);
  }
  return counts;
}

}  // namespace skg::test
