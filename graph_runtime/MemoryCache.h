#pragma once
// The in-memory result cache: node outputs keyed by their content hash, with
// least-recently-used eviction under a byte budget. Thread-safe.

#include <cstddef>
#include <list>
#include <memory>
#include <mutex>
#include <unordered_map>
#include <vector>

#include "Hash.h"
#include "Value.h"

namespace skg {

// All outputs of one node computation, in the order of its type's output ports.
struct CachedResult {
  std::vector<ValuePtr> outputs;
  std::size_t bytes() const;
};
using CachedResultPtr = std::shared_ptr<const CachedResult>;

class MemoryCache {
public:
  explicit MemoryCache(std::size_t budgetBytes) : budget_(budgetBytes) {}

  // A hit moves the entry to the front of the LRU order.
  CachedResultPtr find(const Hash128& key);
  bool contains(const Hash128& key) const;
  // A result larger than the whole budget is not kept (callers still hold it).
  void insert(const Hash128& key, CachedResultPtr result);
  void setBudget(std::size_t bytes);
  void clear();

  struct Stats {
    std::size_t entries = 0, bytes = 0, budget = 0;
    std::size_t hits = 0, misses = 0, evictions = 0;
  };
  Stats stats() const;

private:
  void evictLocked();
  struct Entry {
    Hash128 key;
    CachedResultPtr result;
    std::size_t bytes;
  };
  mutable std::mutex mutex_;
  std::list<Entry> lru_;  // front = most recently used
  std::unordered_map<Hash128, std::list<Entry>::iterator, Hash128Hasher> index_;
  std::size_t budget_;
  std::size_t used_ = 0;
  std::size_t hits_ = 0, misses_ = 0, evictions_ = 0;
};

}  // namespace skg
