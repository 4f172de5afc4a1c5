// Proof that scripts/tsan.sh can fail: a loop through skg::parallelFor whose
// stripes all add into one variable. ThreadSanitizer must report it even
// though parallelFor states the loop's start and end edges to it (the
// stripes are not ordered among themselves). `tsan_canary race-free` runs
// the same loop with one slot per index, which must not be reported.
#include <cstdio>
#include <cstring>
#include <vector>

#include "nodes/common/Parallel.h"

int main(int argc, char** argv) {
  const bool racy = !(argc > 1 && std::strcmp(argv[1], "race-free") == 0);
  std::vector<long> slots(4096, 0);
  long shared = 0;
  // Repeated so that stripes surely land on more than one thread.
  for (int round = 0; round < 50; ++round)
    skg::parallelFor(cv::Range(0, int(slots.size())), [&](const cv::Range& r) {
      for (int i = r.start; i < r.end; ++i) {
        slots[std::size_t(i)] = i;
        if (racy) shared += i;
      }
    });
  long sum = 0;
  for (long v : slots) sum += v;
  std::printf("tsan_canary: %s loop, sum %ld, shared %ld\n", racy ? "racy" : "race-free", sum, shared);
  return sum == 4096L * 4095 / 2 ? 0 : 1;
}
