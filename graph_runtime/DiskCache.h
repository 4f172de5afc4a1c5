#pragma once
// The optional on-disk cache (`--cache-dir`): node results stored under their
// content hash, so a later process re-cooking the same graph reuses them.
//
// Entries are written to a temporary file and renamed into place, and carry a
// magic number, their own key and a checksum of their payload: a truncated,
// corrupt or misplaced entry is detected, deleted and recomputed, never trusted.
//
// Size limit. The folder is kept under a byte limit (`--cache-max-gb`) by
// evicting the least recently used files: a load marks its entry used by
// setting its modification time, a store makes a new one, and eviction removes
// the oldest first. Each process counts what it stores; when its last scan
// plus what it has stored since would pass the limit, it scans the folder and
// evicts until the total is under the limit again (with some headroom, so
// that scans stay rare). Several processes may share the folder (a farm's
// cache): each evicts by the same rule; a file another process removes under
// a reader is still read whole on POSIX, or is missing and recomputed;
// another writer's temporary file is never touched (AtomicFile.h sweeps
// stale ones). The limit is met when the cook's own entries fit in it: an
// entry larger than the whole limit is evicted at the next scan.
//
// Stores in the background. A cook hands each result to store() and goes on;
// one writer thread serialises and writes the entries in order (a cold cook
// then costs little more than one without a cache: bench_cook ColdCook). The
// queue is bounded in bytes, so a cook that outruns the disk waits instead
// of holding every result in memory; load() serves a result still queued;
// flush() and the destructor wait until everything queued is written (a farm
// job's hand-off is complete when its process exits).
//
// The folder also holds the sink ledger (SinkLedger.h) under `sinks/`, whose
// small records are evicted by the same rule.

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <string>
#include <thread>
#include <unordered_map>

#include "MemoryCache.h"
#include "SinkLedger.h"

namespace skg {

class DiskCache {
public:
  static constexpr std::uint64_t kDefaultMaxBytes = 10ull << 30;  // 10 GiB

  // Creates the folder; throws std::runtime_error if it cannot.
  explicit DiskCache(std::filesystem::path dir, std::uint64_t maxBytes = kDefaultMaxBytes);
  ~DiskCache();  // writes what is still queued
  DiskCache(const DiskCache&) = delete;
  DiskCache& operator=(const DiskCache&) = delete;

  // nullptr when absent or invalid; an invalid entry is removed and the
  // reason kept in lastRejection() (for the cook report and tests).
  CachedResultPtr load(const Hash128& key);
  // Best effort: a full disk makes store() a no-op, never a failed cook.
  void store(const Hash128& key, const CachedResult& result);  // written before it returns
  void storeInBackground(const Hash128& key, CachedResultPtr result);
  void flush();  // returns once every queued store is written

  std::filesystem::path entryPath(const Hash128& key) const;
  const std::filesystem::path& dir() const { return dir_; }
  std::string lastRejection() const;
  const SinkLedger& sinks() const { return sinks_; }
  std::uint64_t maxBytes() const { return maxBytes_; }

  struct EvictionStats {
    std::uint64_t bytesBefore = 0, bytesAfter = 0;
    std::size_t filesRemoved = 0;
  };
  // Scans the folder and evicts least recently used files until it holds at
  // most `target` bytes (default: the limit less the headroom).
  EvictionStats evict();
  EvictionStats evictTo(std::uint64_t target);

private:
  void noteStored(std::uint64_t bytes);
  void writerLoop();

  static constexpr std::uint64_t kMaxQueuedBytes = 1ull << 30;

  std::filesystem::path dir_;
  std::uint64_t maxBytes_;
  SinkLedger sinks_;
  mutable std::mutex mutex_;
  std::string lastRejection_;
  std::uint64_t scannedBytes_ = 0;     // folder size at the last scan (0: none yet)
  std::uint64_t storedSinceScan_ = 0;  // bytes this process stored since
  bool scanned_ = false;

  struct Queued {
    Hash128 key;
    CachedResultPtr result;
    std::uint64_t bytes;
  };
  std::mutex queueMutex_;
  std::condition_variable queueChanged_;
  std::deque<Queued> queue_;
  std::unordered_map<Hash128, CachedResultPtr, Hash128Hasher> queuedByKey_;  // what load() may serve
  std::uint64_t queuedBytes_ = 0;
  bool writing_ = false;  // the writer holds an entry it has taken off the queue
  bool stopping_ = false;
  std::thread writer_;
};

}  // namespace skg
