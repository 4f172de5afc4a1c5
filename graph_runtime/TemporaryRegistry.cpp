#include "TemporaryRegistry.h"

#include <unistd.h>

#include <atomic>
#include <cstring>

namespace skg {
namespace {

// A slot is free (0), being filled or emptied (1), or holds a path (2). Only
// the thread that moved a slot to 1 touches its bytes, so a handler that sees
// 2 reads a complete path.
struct Slot {
  std::atomic<int> state{0};
  char path[4096];
};
constexpr int kSlots = 128;
Slot slots[kSlots];

}  // namespace

int registerTemporary(const char* path) {
  const std::size_t n = std::strlen(path);
  if (n >= sizeof(Slot::path)) return -1;
  for (int i = 0; i < kSlots; ++i) {
    Slot& s = slots[i];
    int expected = 0;
    if (!s.state.compare_exchange_strong(expected, 1)) continue;
    std::memcpy(s.path, path, n + 1);
    s.state.store(2);
    return i;
  }
  return -1;
}

void unregisterTemporary(int slot) {
  if (slot < 0 || slot >= kSlots) return;
  Slot& s = slots[slot];
  int expected = 2;
  if (!s.state.compare_exchange_strong(expected, 1)) return;
  s.path[0] = '\0';
  s.state.store(0);
}

int removeOpenTemporaries() {
  int removed = 0;
  for (Slot& s : slots)
    if (s.state.load() == 2 && ::unlink(s.path) == 0) ++removed;
  return removed;
}

int openTemporaryCount() {
  int n = 0;
  for (const Slot& s : slots) n += s.state.load() == 2;
  return n;
}

}  // namespace skg
