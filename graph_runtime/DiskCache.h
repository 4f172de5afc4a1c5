#pragma once
// The optional on-disk cache (`--cache-dir`): node results stored under their
// content hash, so a later process re-cooking the same graph reuses them.
//
// Entries are written to a temporary file and renamed into place, and carry a
// magic number, their own key and a checksum of their payload: a truncated,
// corrupt or misplaced entry is detected, deleted and recomputed, never trusted.

#include <filesystem>
#include <string>

#include "MemoryCache.h"

namespace skg {

class DiskCache {
public:
  explicit DiskCache(std::filesystem::path dir);  // creates the folder; throws std::runtime_error if it cannot

  // nullptr when absent or invalid; an invalid entry is removed and the
  // reason kept in lastRejection() (for the cook report and tests).
  CachedResultPtr load(const Hash128& key);
  // Best effort: a full disk makes store() a no-op, never a failed cook.
  void store(const Hash128& key, const CachedResult& result);

  std::filesystem::path entryPath(const Hash128& key) const;
  const std::filesystem::path& dir() const { return dir_; }
  std::string lastRejection() const;

private:
  std::filesystem::path dir_;
  mutable std::mutex mutex_;
  std::string lastRejection_;
};

}  // namespace skg
