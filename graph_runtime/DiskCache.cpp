#include "DiskCache.h"

#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "AtomicFile.h"
#include "BinaryIO.h"

namespace skg {
namespace {

constexpr char kMagic[8] = {'S', 'K', 'G', 'C', 'A', 'C', 'H', 'E'};
constexpr std::uint32_t kEntryVersion = 3;  // 2: normal maps carry their space; 3: size and checksum trail the payload

Hash128 checksum(const unsigned char* data, std::size_t size) {
  Hasher h;
  h.append(data, size);
  return h.finish();
}

}  // namespace

DiskCache::DiskCache(std::filesystem::path dir, std::uint64_t maxBytes)
    : dir_(std::move(dir)), maxBytes_(maxBytes), sinks_(dir_ / "sinks") {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec || !std::filesystem::is_directory(dir_))
    throw std::runtime_error("cache folder " + dir_.string() + " cannot be created: " + ec.message());
}

std::filesystem::path DiskCache::entryPath(const Hash128& key) const {
  const std::string hex = key.hex();
  return dir_ / hex.substr(0, 2) / (hex + ".sgc");
}

DiskCache::~DiskCache() {
  {
    std::lock_guard lock(queueMutex_);
    stopping_ = true;
  }
  queueChanged_.notify_all();
  if (writer_.joinable()) writer_.join();  // the writer empties the queue before it stops
}

void DiskCache::storeInBackground(const Hash128& key, CachedResultPtr result) {
  if (!result) return;
  const std::uint64_t bytes = result->bytes();
  std::unique_lock lock(queueMutex_);
  if (!writer_.joinable()) writer_ = std::thread([this] { writerLoop(); });
  // Back-pressure: a cook may not run ahead of the disk by more than the bound
  // (a single entry larger than the bound still goes, alone).
  queueChanged_.wait(lock, [&] { return queuedBytes_ == 0 || queuedBytes_ + bytes <= kMaxQueuedBytes; });
  queuedByKey_[key] = result;
  queue_.push_back({key, std::move(result), bytes});
  queuedBytes_ += bytes;
  queueChanged_.notify_all();
}

void DiskCache::flush() {
  std::unique_lock lock(queueMutex_);
  queueChanged_.wait(lock, [&] { return queue_.empty() && !writing_; });
}

void DiskCache::writerLoop() {
  std::unique_lock lock(queueMutex_);
  for (;;) {
    queueChanged_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
    if (queue_.empty()) return;  // stopping, and nothing left to write
    Queued q = std::move(queue_.front());
    queue_.pop_front();
    writing_ = true;
    lock.unlock();
    store(q.key, *q.result);
    lock.lock();
    writing_ = false;
    queuedBytes_ -= q.bytes;
    // Only this entry's own result leaves the map (a later store of the same key may be queued).
    if (auto it = queuedByKey_.find(q.key); it != queuedByKey_.end() && it->second == q.result) queuedByKey_.erase(it);
    queueChanged_.notify_all();
  }
}

std::string DiskCache::lastRejection() const {
  std::lock_guard lock(mutex_);
  return lastRejection_;
}

CachedResultPtr DiskCache::load(const Hash128& key) {
  {
    std::lock_guard lock(queueMutex_);
    if (auto it = queuedByKey_.find(key); it != queuedByKey_.end()) return it->second;
  }
  const std::filesystem::path path = entryPath(key);
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return nullptr;
  // One read of the whole entry (a normal map is 100 MB; a byte iterator is 4x slower).
  std::vector<unsigned char> data(static_cast<std::size_t>(std::max<std::streamoff>(0, in.tellg())));
  in.seekg(0);
  in.read(reinterpret_cast<char*>(data.data()), static_cast<std::streamsize>(data.size()));
  data.resize(static_cast<std::size_t>(std::max<std::streamsize>(0, in.gcount())));
  auto reject = [&](const std::string& why) -> CachedResultPtr {
    std::error_code ec;
    std::filesystem::remove(path, ec);
    std::lock_guard lock(mutex_);
    lastRejection_ = path.string() + ": " + why;
    return nullptr;
  };
  // Layout: magic, version, key | payload | payload size, checksum. The size
  // and checksum trail the payload because the payload is streamed (store()).
  const std::size_t header = sizeof kMagic + 4 + 16, trailer = 8 + 16;
  if (data.size() < header + trailer) return reject("truncated entry");
  if (std::memcmp(data.data(), kMagic, sizeof kMagic) != 0) return reject("not a cache entry");
  try {
    BinaryReader r(data.data() + sizeof kMagic, data.size() - sizeof kMagic);
    if (r.u32() != kEntryVersion) return reject("entry from another cache version");
    Hash128 stored;
    stored.hi = r.u64();
    stored.lo = r.u64();
    if (stored != key) return reject("entry stored under the wrong key");
    const unsigned char* tail = data.data() + data.size() - trailer;
    std::uint64_t payloadSize;
    std::memcpy(&payloadSize, tail, 8);
    if (payloadSize != data.size() - header - trailer) return reject("truncated entry");
    const unsigned char* payload = data.data() + header;
    Hash128 sum;
    std::memcpy(&sum.hi, tail + 8, 8);
    std::memcpy(&sum.lo, tail + 16, 8);
    if (sum != checksum(payload, payloadSize)) return reject("checksum mismatch (corrupt entry)");
    BinaryReader pr(payload, payloadSize);
    auto result = std::make_shared<CachedResult>();
    const std::uint32_t count = pr.u32();
    for (std::uint32_t i = 0; i < count; ++i) result->outputs.push_back(pr.u32() ? readValue(pr) : nullptr);
    if (pr.remaining() != 0) return reject("trailing bytes in entry");
    std::error_code ec;  // used now: the last to be evicted
    std::filesystem::last_write_time(path, std::filesystem::file_time_type::clock::now(), ec);
    return result;
  } catch (const std::exception& e) {
    return reject(e.what());
  }
}

void DiskCache::store(const Hash128& key, const CachedResult& result) {
  std::uint64_t written = 0;
  // Not durable: a torn entry after a power cut fails its checksum and is
  // recomputed, so the cache need not pay for an fsync per entry.
  try {
    AtomicFile file(entryPath(key), {FileKind::Any, false});
    BinaryWriter header;
    header.bytes(kMagic, sizeof kMagic);
    header.u32(kEntryVersion);
    header.u64(key.hi);
    header.u64(key.lo);
    file.write({reinterpret_cast<const char*>(header.buffer().data()), header.buffer().size()});
    // The payload goes to the file as it is serialised, checksummed on the way.
    Hasher sum;
    std::uint64_t payloadSize = 0;
    BinaryWriter payload([&](const unsigned char* data, std::size_t size) {
      sum.append(data, size);
      payloadSize += size;
      file.write({reinterpret_cast<const char*>(data), size});
    });
    payload.u32(static_cast<std::uint32_t>(result.outputs.size()));
    for (const ValuePtr& v : result.outputs) {
      payload.u32(v ? 1 : 0);
      if (v) writeValue(payload, *v);
    }
    payload.flush();
    const Hash128 digest = sum.finish();
    BinaryWriter trailer;
    trailer.u64(payloadSize);
    trailer.u64(digest.hi);
    trailer.u64(digest.lo);
    file.write({reinterpret_cast<const char*>(trailer.buffer().data()), trailer.buffer().size()});
    file.commit();
    written = header.buffer().size() + payloadSize + trailer.buffer().size();
  } catch (const std::exception&) {
    // A cache that cannot be written (a full disk, no memory for a buffer)
    // costs only speed; and this runs on the writer thread, which nothing may end.
    return;
  }
  noteStored(written);
}

void DiskCache::noteStored(std::uint64_t bytes) {
  {
    std::lock_guard lock(mutex_);
    storedSinceScan_ += bytes;
    if (scanned_ && scannedBytes_ + storedSinceScan_ <= maxBytes_) return;
  }
  evict();
}

DiskCache::EvictionStats DiskCache::evict() {
  // A tenth of headroom: a cook that stores steadily scans about every
  // tenth of the limit, not at every entry.
  return evictTo(maxBytes_ - maxBytes_ / 10);
}

DiskCache::EvictionStats DiskCache::evictTo(std::uint64_t target) {
  namespace fs = std::filesystem;
  struct Entry {
    fs::file_time_type used;
    std::uint64_t size;
    fs::path path;
  };
  std::vector<Entry> entries;
  EvictionStats stats;
  std::error_code ec;
  // Two levels: the hash-prefix folders and sinks/. Nothing here is deeper.
  for (const auto& top : fs::directory_iterator(dir_, ec)) {
    std::error_code ec2;
    if (!top.is_directory(ec2)) continue;
    for (const auto& e : fs::directory_iterator(top.path(), ec2)) {
      std::error_code ec3;
      if (!e.is_regular_file(ec3)) continue;
      if (e.path().filename().string().find(".tmp-skg-") != std::string::npos) continue;  // another writer's
      const auto size = e.file_size(ec3);
      const auto used = e.last_write_time(ec3);
      if (ec3) continue;  // removed meanwhile
      entries.push_back({used, size, e.path()});
      stats.bytesBefore += size;
    }
  }
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) { return a.used < b.used; });
  std::uint64_t total = stats.bytesBefore;
  for (const Entry& e : entries) {
    if (total <= target) break;
    std::error_code rm;
    fs::remove(e.path, rm);  // another process may have removed it first
    total -= e.size;
    ++stats.filesRemoved;
  }
  stats.bytesAfter = total;
  std::lock_guard lock(mutex_);
  scannedBytes_ = total;
  storedSinceScan_ = 0;
  scanned_ = true;
  return stats;
}

}  // namespace skg
