#include "MemoryCache.h"

namespace skg {

std::size_t CachedResult::bytes() const {
  std::size_t n = 64;
  for (const ValuePtr& v : outputs)
    if (v) n += v->bytes();
  return n;
}

CachedResultPtr MemoryCache::find(const Hash128& key) {
  std::lock_guard lock(mutex_);
  auto it = index_.find(key);
  if (it == index_.end()) {
    ++misses_;
    return nullptr;
  }
  ++hits_;
  lru_.splice(lru_.begin(), lru_, it->second);
  return it->second->result;
}

bool MemoryCache::contains(const Hash128& key) const {
  std::lock_guard lock(mutex_);
  return index_.count(key) != 0;
}

void MemoryCache::insert(const Hash128& key, CachedResultPtr result) {
  const std::size_t bytes = result->bytes();
  std::lock_guard lock(mutex_);
  if (auto it = index_.find(key); it != index_.end()) {
    used_ -= it->second->bytes;
    lru_.erase(it->second);
    index_.erase(it);
  }
  if (bytes > budget_) return;
  lru_.push_front(Entry{key, std::move(result), bytes});
  index_[key] = lru_.begin();
  used_ += bytes;
  evictLocked();
}

void MemoryCache::setBudget(std::size_t bytes) {
  std::lock_guard lock(mutex_);
  budget_ = bytes;
  evictLocked();
}

void MemoryCache::clear() {
  std::lock_guard lock(mutex_);
  lru_.clear();
  index_.clear();
  used_ = 0;
}

void MemoryCache::evictLocked() {
  while (used_ > budget_ && !lru_.empty()) {
    used_ -= lru_.back().bytes;
    index_.erase(lru_.back().key);
    lru_.pop_back();
    ++evictions_;
  }
}

MemoryCache::Stats MemoryCache::stats() const {
  std::lock_guard lock(mutex_);
  return Stats{index_.size(), used_, budget_, hits_, misses_, evictions_};
}

}  // namespace skg
