#include "SinkLedger.h"

#include <fstream>
#include <sstream>

#include "AtomicFile.h"

namespace skg {
namespace {

namespace fs = std::filesystem;

constexpr int kRecordVersion = 1;
constexpr std::uintmax_t kMaxRecordBytes = 1 << 20;  // a record lists a few files

struct FileStamp {
  std::uint64_t size = 0;
  std::int64_t mtime = 0;
};

std::optional<FileStamp> stampOf(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return std::nullopt;
  const auto size = fs::file_size(path, ec);
  if (ec) return std::nullopt;
  const auto mtime = fs::last_write_time(path, ec);
  if (ec) return std::nullopt;
  return FileStamp{size, static_cast<std::int64_t>(mtime.time_since_epoch().count())};
}

}  // namespace

fs::path SinkLedger::recordPath(const Hash128& sinkHash) const { return dir_ / (sinkHash.hex() + ".json"); }

void SinkLedger::record(const Hash128& sinkHash, const SinkRecord& record) const {
  nlohmann::json files = nlohmann::json::array();
  for (const std::string& f : record.files) {
    const std::optional<FileStamp> s = stampOf(f);
    if (!s) return;  // a file already gone cannot be vouched for
    files.push_back({{"path", f}, {"size", s->size}, {"mtime", s->mtime}});
  }
  const nlohmann::json doc = {{"version", kRecordVersion}, {"hash", sinkHash.hex()}, {"files", files}, {"report", record.report}};
  try {
    writeFileAtomically(recordPath(sinkHash), doc.dump(1) + "\n", {FileKind::Json, false});
  } catch (const std::exception&) {
    // Only speed is lost: the sink is cooked again next time.
  }
}

std::optional<SinkRecord> SinkLedger::upToDate(const Hash128& sinkHash) const {
  const fs::path path = recordPath(sinkHash);
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec || size > kMaxRecordBytes) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  const nlohmann::json doc = nlohmann::json::parse(text.str(), nullptr, false);
  // Checked by type before use: a damaged record is no record.
  if (!doc.is_object() || doc.value("version", 0) != kRecordVersion || doc.value("hash", "") != sinkHash.hex()) return std::nullopt;
  const auto files = doc.find("files");
  if (files == doc.end() || !files->is_array()) return std::nullopt;
  SinkRecord r;
  for (const nlohmann::json& f : *files) {
    if (!f.is_object() || !f.contains("path") || !f["path"].is_string() || !f.contains("size") ||
        !f["size"].is_number_unsigned() || !f.contains("mtime") || !f["mtime"].is_number_integer())
      return std::nullopt;
    const std::string file = f["path"].get<std::string>();
    const std::optional<FileStamp> now = stampOf(file);
    if (!now || now->size != f["size"].get<std::uint64_t>() || now->mtime != f["mtime"].get<std::int64_t>()) return std::nullopt;
    r.files.push_back(file);
  }
  if (const auto rep = doc.find("report"); rep != doc.end()) r.report = *rep;
  // The record is in use: eviction (DiskCache.h) goes by modification time.
  fs::last_write_time(path, fs::file_time_type::clock::now(), ec);
  return r;
}

}  // namespace skg
