#include "DiskCache.h"

#include <unistd.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "AtomicFile.h"
#include "BinaryIO.h"

namespace skg {
namespace {

constexpr char kMagic[8] = {'S', 'K', 'G', 'C', 'A', 'C', 'H', 'E'};
constexpr std::uint32_t kEntryVersion = 2;  // 2: normal maps carry their space

Hash128 checksum(const unsigned char* data, std::size_t size) {
  Hasher h;
  h.append(data, size);
  return h.finish();
}

}  // namespace

DiskCache::DiskCache(std::filesystem::path dir) : dir_(std::move(dir)) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec || !std::filesystem::is_directory(dir_))
    throw std::runtime_error("cache folder " + dir_.string() + " cannot be created: " + ec.message());
}

std::filesystem::path DiskCache::entryPath(const Hash128& key) const {
  const std::string hex = key.hex();
  return dir_ / hex.substr(0, 2) / (hex + ".sgc");
}

std::string DiskCache::lastRejection() const {
  std::lock_guard lock(mutex_);
  return lastRejection_;
}

CachedResultPtr DiskCache::load(const Hash128& key) {
  const std::filesystem::path path = entryPath(key);
  std::ifstream in(path, std::ios::binary);
  if (!in) return nullptr;
  const std::vector<unsigned char> data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto reject = [&](const std::string& why) -> CachedResultPtr {
    std::error_code ec;
    std::filesystem::remove(path, ec);
    std::lock_guard lock(mutex_);
    lastRejection_ = path.string() + ": " + why;
    return nullptr;
  };
  const std::size_t header = sizeof kMagic + 4 + 16 + 8;
  if (data.size() < header + 16) return reject("truncated entry");
  if (std::memcmp(data.data(), kMagic, sizeof kMagic) != 0) return reject("not a cache entry");
  try {
    BinaryReader r(data.data() + sizeof kMagic, data.size() - sizeof kMagic);
    if (r.u32() != kEntryVersion) return reject("entry from another cache version");
    Hash128 stored;
    stored.hi = r.u64();
    stored.lo = r.u64();
    if (stored != key) return reject("entry stored under the wrong key");
    const std::uint64_t payloadSize = r.u64();
    if (payloadSize != data.size() - header - 16) return reject("truncated entry");
    const unsigned char* payload = data.data() + header;
    Hash128 sum;
    std::memcpy(&sum.hi, payload + payloadSize, 8);
    std::memcpy(&sum.lo, payload + payloadSize + 8, 8);
    if (sum != checksum(payload, payloadSize)) return reject("checksum mismatch (corrupt entry)");
    BinaryReader pr(payload, payloadSize);
    auto result = std::make_shared<CachedResult>();
    const std::uint32_t count = pr.u32();
    for (std::uint32_t i = 0; i < count; ++i) result->outputs.push_back(pr.u32() ? readValue(pr) : nullptr);
    if (pr.remaining() != 0) return reject("trailing bytes in entry");
    return result;
  } catch (const std::exception& e) {
    return reject(e.what());
  }
}

void DiskCache::store(const Hash128& key, const CachedResult& result) {
  BinaryWriter payload;
  payload.u32(static_cast<std::uint32_t>(result.outputs.size()));
  for (const ValuePtr& v : result.outputs) {
    payload.u32(v ? 1 : 0);
    if (v) writeValue(payload, *v);
  }
  const auto& p = payload.buffer();
  BinaryWriter entry;
  entry.bytes(kMagic, sizeof kMagic);
  entry.u32(kEntryVersion);
  entry.u64(key.hi);
  entry.u64(key.lo);
  entry.u64(p.size());
  entry.bytes(p.data(), p.size());
  const Hash128 sum = checksum(p.data(), p.size());
  entry.u64(sum.hi);
  entry.u64(sum.lo);

  // Not durable: a torn entry after a power cut fails its checksum and is
  // recomputed, so the cache need not pay for an fsync per entry.
  try {
    writeFileAtomically(entryPath(key),
                        std::string_view(reinterpret_cast<const char*>(entry.buffer().data()), entry.buffer().size()),
                        {FileKind::Any, false});
  } catch (const std::runtime_error&) {
    // A cache that cannot be written costs only speed.
  }
}

}  // namespace skg
