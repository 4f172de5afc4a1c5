#include "AtomicFile.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <mutex>
#include <random>
#include <stdexcept>
#include <unordered_map>

#include "TemporaryRegistry.h"

namespace skg {
namespace fs = std::filesystem;

namespace {

constexpr std::string_view kTempMarker = ".tmp-skg-";

// The host part of temporary names: letters and digits only, so that the name
// parses back unambiguously ("-" separates its fields).
const std::string& hostTag() {
  static const std::string tag = [] {
    std::string s;
    for (const char c : hostName()) {
      if (s.size() == 32) break;
      s.push_back(std::isalnum(static_cast<unsigned char>(c)) ? c : '_');
    }
    return s.empty() ? std::string("host") : s;
  }();
  return tag;
}

// The process's umask, read without changing it (umask() would change it for
// every thread for a moment). Linux reports it in /proc/self/status.
// Read per new file: the umask can change while the process runs.
mode_t processUmask() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("Umask:", 0) == 0) return static_cast<mode_t>(std::stoul(line.substr(6), nullptr, 8));
  return static_cast<mode_t>(022);
}

std::string uniqueSuffix() {
  static std::atomic<unsigned long> counter{0};
  thread_local std::mt19937_64 rng{std::random_device{}() ^ (static_cast<std::uint64_t>(::getpid()) << 32)};
  char buf[96];
  std::snprintf(buf, sizeof buf, "%s-%ld-%lu-%08lx", hostTag().c_str(), static_cast<long>(::getpid()),
                counter.fetch_add(1), static_cast<unsigned long>(rng() & 0xffffffffUL));
  return buf;
}

fs::path temporaryNameBeside(const fs::path& target) {
  std::string stem = target.stem().string();
  if (stem.size() > 120) stem.resize(120);  // keep the whole name under NAME_MAX
  std::string ext = target.extension().string();
  if (ext.size() > 16) ext.clear();
  return target.parent_path() / ("." + stem + std::string(kTempMarker) + uniqueSuffix() + ext);
}

bool kindsCompatible(FileKind expected, FileKind existing) {
  if (existing == FileKind::Any) return true;  // an empty file
  // A writer whose kind has no signature here (a cache entry, a BMP) may
  // replace only data of no recognised kind: never text, JSON or a known format.
  if (expected == FileKind::Any) return existing == FileKind::Unknown;
  if (expected == FileKind::Text) return existing == FileKind::Text || existing == FileKind::Json;
  return expected == existing;
}

std::string describeNonRegular(const struct stat& st) {
  if (S_ISDIR(st.st_mode)) return "is a folder";
  if (S_ISFIFO(st.st_mode)) return "is a FIFO (named pipe)";
  if (S_ISSOCK(st.st_mode)) return "is a socket";
  if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode)) return "is a device";
  return "is not a regular file";
}

std::string firstBytesOf(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string bytes(64, '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  bytes.resize(static_cast<std::size_t>(std::max<std::streamsize>(in.gcount(), 0)));
  return bytes;
}

}  // namespace

std::string lowerExtension(const fs::path& p) {
  std::string e = p.extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

FileKind fileKindForExtension(const fs::path& path) {
  const std::string e = lowerExtension(path);
  if (e == ".png") return FileKind::Png;
  if (e == ".jpg" || e == ".jpeg") return FileKind::Jpeg;
  if (e == ".tif" || e == ".tiff") return FileKind::Tiff;
  if (e == ".exr") return FileKind::OpenExr;
  if (e == ".hdr") return FileKind::Hdr;
  if (e == ".json" || e == ".gltf") return FileKind::Json;
  if (e == ".glb") return FileKind::Glb;
  if (e == ".txt" || e == ".obj" || e == ".mtl" || e == ".csv" || e == ".log") return FileKind::Text;
  return FileKind::Any;
}

FileKind sniffFileKind(std::string_view b) {
  if (b.empty()) return FileKind::Any;
  auto starts = [&](std::string_view magic) { return b.substr(0, magic.size()) == magic; };
  if (starts("\x89PNG\r\n\x1a\n")) return FileKind::Png;
  if (starts("\xFF\xD8\xFF")) return FileKind::Jpeg;
  if (starts(std::string_view("II*\0", 4)) || starts(std::string_view("MM\0*", 4)) || starts(std::string_view("II+\0", 4)) ||
      starts(std::string_view("MM\0+", 4)))
    return FileKind::Tiff;
  if (starts("\x76\x2F\x31\x01")) return FileKind::OpenExr;
  if (starts("#?RADIANCE") || starts("#?RGBE")) return FileKind::Hdr;
  if (starts("glTF")) return FileKind::Glb;
  std::string_view t = b;
  if (t.substr(0, 3) == "\xEF\xBB\xBF") t.remove_prefix(3);
  bool text = true;
  for (unsigned char c : t)
    if (c == 0 || (c < 0x20 && c != '\n' && c != '\r' && c != '\t' && c != '\f')) text = false;
  if (!text) return FileKind::Unknown;
  const auto first = t.find_first_not_of(" \t\r\n");
  if (first != std::string_view::npos && (t[first] == '{' || t[first] == '[')) return FileKind::Json;
  return FileKind::Text;
}

const char* fileKindName(FileKind kind) {
  switch (kind) {
    case FileKind::Any: return "any file";
    case FileKind::Png: return "a PNG image";
    case FileKind::Jpeg: return "a JPEG image";
    case FileKind::Tiff: return "a TIFF image";
    case FileKind::OpenExr: return "an OpenEXR image";
    case FileKind::Hdr: return "a Radiance HDR image";
    case FileKind::Json: return "JSON";
    case FileKind::Glb: return "a glTF binary";
    case FileKind::Text: return "text";
    case FileKind::Unknown: return "binary data of an unknown kind";
  }
  return "?";
}

std::string hostName() {
  std::array<char, 256> buf{};
  return ::gethostname(buf.data(), buf.size() - 1) == 0 ? std::string(buf.data()) : std::string();
}

bool isSkinGraphTemporaryName(std::string_view name) {
  return !name.empty() && name.front() == '.' && name.find(kTempMarker) != std::string_view::npos;
}

fs::path followLinks(const fs::path& destination) {
  std::error_code ec;
  fs::path p = fs::absolute(destination, ec);
  if (ec) p = destination;
  for (int hops = 0; hops < 40; ++hops) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return p;
    const fs::path to = fs::read_symlink(p, ec);
    if (ec) return p;
    // No lexical clean-up: ".." after a linked folder means what the kernel says.
    p = to.is_absolute() ? to : p.parent_path() / to;
  }
  throw std::runtime_error(destination.string() + ": too many levels of symbolic links");
}

int sweepStaleTemporaries(const fs::path& folder, double maxAgeSeconds) {
  int removed = 0;
  std::error_code ec;
  const auto now = fs::file_time_type::clock::now();
  for (auto it = fs::directory_iterator(folder, ec); !ec && it != fs::directory_iterator(); it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (!isSkinGraphTemporaryName(name)) continue;
    struct stat st {};
    if (::lstat(it->path().c_str(), &st) != 0 || !S_ISREG(st.st_mode)) continue;
    bool stale = false;
    // ".<stem>.tmp-skg-<host>-<pid>-<n>-<random><ext>"
    const std::string fields = name.substr(name.find(kTempMarker) + kTempMarker.size());
    const auto dash = fields.find('-');
    if (dash != std::string::npos && fields.substr(0, dash) == hostTag()) {
      const long pid = std::strtol(fields.c_str() + dash + 1, nullptr, 10);
      if (pid > 0 && pid != ::getpid() && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) stale = true;
    }
    std::error_code tec;
    const auto written = fs::last_write_time(it->path(), tec);
    if (!tec && std::chrono::duration<double>(now - written).count() > maxAgeSeconds) stale = true;
    if (stale && ::unlink(it->path().c_str()) == 0) ++removed;
  }
  return removed;
}

namespace {

// A sweep reads the whole folder, so it runs at most once a minute per folder
// and process: a cook writing 20,000 files into one folder would otherwise
// scan it 20,000 times. A process's first write into a folder always sweeps
// it, so the cook or editor session after a killed one cleans up after it.
void sweepIfDue(const fs::path& folder) {
  static std::mutex mutex;
  static std::unordered_map<std::string, std::chrono::steady_clock::time_point> lastSweep;
  static pid_t owner = 0;
  const auto now = std::chrono::steady_clock::now();
  {
    std::lock_guard lock(mutex);
    // A forked child inherits the map, but not the sweeps: it is a new process.
    if (owner != ::getpid()) {
      lastSweep.clear();
      owner = ::getpid();
    }
    auto [it, fresh] = lastSweep.try_emplace(folder.string(), now);
    if (!fresh && now - it->second < std::chrono::minutes(1)) return;
    it->second = now;
  }
  sweepStaleTemporaries(folder);
}

}  // namespace

AtomicFile::AtomicFile(const fs::path& destination, AtomicWriteOptions options)
    : destination_(destination), options_(options) {
  const std::string name = destination.string();
  if (destination.empty() || destination.filename().empty()) throw std::runtime_error(name + ": not a file name");
  if (options_.kind == FileKind::Any) options_.kind = fileKindForExtension(destination);
  target_ = followLinks(destination);
  const std::string via = target_ == fs::absolute(destination) ? std::string() : " (the link's target " + target_.string() + ")";

  struct stat st {};
  if (::stat(target_.c_str(), &st) == 0) {
    if (!S_ISREG(st.st_mode)) throw std::runtime_error(name + via + ": " + describeNonRegular(st) + "; SkinGraph only replaces regular files");
    const FileKind existing = sniffFileKind(firstBytesOf(target_));
    if (!kindsCompatible(options_.kind, existing))
      throw std::runtime_error(name + via + ": already exists and holds " + fileKindName(existing) + ", not " +
                               (options_.kind == FileKind::Any ? std::string("what is being written") : fileKindName(options_.kind)) +
                               "; SkinGraph does not replace a file of another kind (move it away or choose another path)");
    replacing_ = true;
    mode_ = st.st_mode & 07777;
    uid_ = st.st_uid;
    gid_ = st.st_gid;
  } else if (errno != ENOENT) {
    throw std::runtime_error(name + via + ": cannot be examined (" + std::strerror(errno) + ")");
  }

  const fs::path folder = target_.parent_path();
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw std::runtime_error(name + ": cannot create the folder " + folder.string() + " (" + ec.message() + ")");
  sweepIfDue(folder);

  for (int attempt = 0; attempt < 8 && fd_ < 0; ++attempt) {
    temporary_ = temporaryNameBeside(target_);
    fd_ = ::open(temporary_.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
    if (fd_ < 0 && errno != EEXIST) break;
  }
  if (fd_ < 0) throw std::runtime_error(name + ": cannot create a temporary file in " + folder.string() + " (" + std::strerror(errno) + ")");
  temporarySlot_ = registerTemporary(temporary_.c_str());
}

AtomicFile::~AtomicFile() { discard(); }

void AtomicFile::discard() {
  if (committed_) return;
  committed_ = true;  // nothing left to do after this
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  ::unlink(temporary_.c_str());
  unregisterTemporary(temporarySlot_);
  temporarySlot_ = -1;
}

void AtomicFile::fail(const std::string& what, int error) {
  discard();
  throw std::runtime_error(destination_.string() + ": " + what + " (" + std::strerror(error) + "); the previous file is unchanged");
}

void AtomicFile::write(std::string_view bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("writing failed", errno);
    }
    done += static_cast<std::size_t>(n);
  }
}

void AtomicFile::commit() {
  if (committed_) throw std::logic_error("AtomicFile::commit called twice");
  if (options_.durable && ::fsync(fd_) != 0) fail("flushing to disk failed", errno);
  if (replacing_) {
    if (::fchmod(fd_, mode_) != 0) fail("cannot keep the file's permissions", errno);
    // Keeping the owner needs privileges when it is another user's file; the
    // group alone is often still allowed. Neither failing is an error.
    if ((uid_ != ::geteuid() || gid_ != ::getegid()) && ::fchown(fd_, uid_, gid_) != 0) (void)::fchown(fd_, -1, gid_);
  } else if (::fchmod(fd_, 0666 & ~processUmask()) != 0) {
    fail("cannot set the file's permissions", errno);
  }
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) fail("closing the written file failed", errno);
  if (::rename(temporary_.c_str(), target_.c_str()) != 0) fail("cannot move the written file into place", errno);
  committed_ = true;
  unregisterTemporary(temporarySlot_);
  temporarySlot_ = -1;
  if (options_.durable) {
    const int dfd = ::open(target_.parent_path().c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) {
      ::fsync(dfd);
      ::close(dfd);
    }
  }
}

void writeFileAtomically(const fs::path& path, std::string_view contents, AtomicWriteOptions options) {
  AtomicFile file(path, options);
  file.write(contents);
  file.commit();
}

}  // namespace skg
