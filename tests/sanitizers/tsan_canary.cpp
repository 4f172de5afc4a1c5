// Proof that scripts/tsan.sh can fail: a loop through skg::parallelFor whose
// two stripes both add into one variable. ThreadSanitizer must report it
// even though parallelFor states the loop's start and end edges to it (the
// stripes are not ordered among themselves). `tsan_canary race-free` runs the
// same loop with one slot per stripe, which must not be reported.
//
// The stripes meet before they write, so they surely run on two threads
// even on a loaded machine (one thread running both would hide the race).
// The meeting uses relaxed atomics, which order nothing for ThreadSanitizer.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <thread>

#include "nodes/common/Parallel.h"

int main(int argc, char** argv) {
  const bool racy = !(argc > 1 && std::strcmp(argv[1], "race-free") == 0);
  long slots[2] = {0, 0};
  long shared = 0;
  std::atomic<int> arrived{0};
  bool met = true;
  skg::parallelFor(
      cv::Range(0, 2),
      [&](const cv::Range& r) {
        arrived.fetch_add(1, std::memory_order_relaxed);
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
        while (arrived.load(std::memory_order_relaxed) < 2 && std::chrono::steady_clock::now() < deadline)
          std::this_thread::sleep_for(std::chrono::milliseconds(1));
        for (int i = r.start; i < r.end; ++i) {
          slots[i] = i + 1;
          if (racy) shared += i + 1;
        }
      },
      2.0);
  met = arrived.load() == 2;
  std::printf("tsan_canary: %s loop, slots %ld %ld, shared %ld%s\n", racy ? "racy" : "race-free", slots[0], slots[1], shared,
              met ? "" : " (the stripes never ran at once)");
  return slots[0] == 1 && slots[1] == 2 ? 0 : 1;
}
