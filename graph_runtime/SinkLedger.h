#pragma once
// What each sink last wrote, so that an unchanged re-cook does not rewrite
// its files (skingraph-cook with --cache-dir; docs/pipelines.md).
//
// A sink's content hash (NodeHash.h) covers its type, parameters, resolved
// output path and the hashes of everything upstream. After a sink writes, the
// ledger records under that hash each file it wrote with the file's size and
// modification time, and the figures it reported. A later cook of a sink with
// the same hash finds the record; if every file is still there with the same
// size and time (the test make and Ninja use), the files already hold what
// this sink would write and the sink is up to date: nothing upstream of it is
// computed or loaded. A file that was deleted, replaced or touched fails the
// test and the sink is cooked again.
//
// Records are small JSON files written atomically, one per hash, in a folder
// of the disk cache; a record that cannot be read or is malformed counts as
// absent. Records are evicted with the cache entries (DiskCache.h).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "Hash.h"

namespace skg {

struct SinkRecord {
  std::vector<std::string> files;  // as the sink reported them
  nlohmann::json report;           // the sink's figures (TextureStats), or null
};

class SinkLedger {
public:
  explicit SinkLedger(std::filesystem::path dir) : dir_(std::move(dir)) {}

  // Best effort, like cache stores: a record that cannot be written costs a
  // rewrite next time, never a failed cook.
  void record(const Hash128& sinkHash, const SinkRecord& record) const;
  // The record when every file it lists is unchanged since it was written.
  std::optional<SinkRecord> upToDate(const Hash128& sinkHash) const;

  std::filesystem::path recordPath(const Hash128& sinkHash) const;

private:
  std::filesystem::path dir_;
};

}  // namespace skg
