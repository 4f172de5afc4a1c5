#pragma once
// Writing a file so that anyone reading its final path sees either the file
// that was there before or the whole new one, never a mix, and so that the
// write leaves nothing behind whatever way it ends.
//
// Every writer in SkinGraph (images, meshes, JSON, graph saves, autosaves,
// reports, cache entries) goes through an AtomicFile:
//
//  - The destination is resolved first. A symbolic link is followed to its
//    target (a link stays a link: the target is what gets replaced). An
//    existing destination must be a regular file of the kind being written
//    (FileKind, told by its first bytes): a folder, a device, a FIFO or, say,
//    a text file where a PNG is to go is refused with the reason, never
//    replaced. A writer of a kind with no signature here (FileKind::Any)
//    replaces only an empty file or data of no recognised kind.
//  - The temporary file sits beside the final target (same file system, so the
//    rename is atomic) under a name unique to this write and this process:
//    ".<name>.tmp-skg-<host>-<pid>-<n>-<random><ext>" — the extension is kept
//    because OpenImageIO picks the format from it. It is created with
//    O_CREAT | O_EXCL, so two writers (threads or processes) never share one.
//  - commit() flushes the data (unless the write is marked not durable, as
//    cache entries are: they carry a checksum instead), gives the file the
//    replaced file's mode and owner (a new file gets 0666 less the umask),
//    renames it over the target and flushes the folder. Across processes the
//    last complete rename wins.
//  - The destructor removes the temporary if commit() did not happen, so an
//    exception or a cancelled cook leaves nothing. Temporaries a killed
//    process left behind are removed by the next process that writes into
//    the same folder (its first write there sweeps it, and again at most once
//    a minute): those whose process is gone (same host, PID not running) and
//    any older than an hour.
//
// Errors are std::runtime_error whose message starts with the destination's
// path and carries the system's own reason (errno read at the failing call).

#include <filesystem>
#include <string>
#include <string_view>

namespace skg {

// What a file holds, told from its first bytes (for refusing to replace a file
// of another kind) or expected from a destination's extension.
enum class FileKind { Any, Png, Jpeg, Tiff, OpenExr, Hdr, Json, Glb, Text, Unknown };

FileKind fileKindForExtension(const std::filesystem::path& path);
// The extension with its dot, lower-cased ("x.EXR" -> ".exr"): how file kinds
// and formats are told from names.
std::string lowerExtension(const std::filesystem::path& path);
FileKind sniffFileKind(std::string_view firstBytes);
const char* fileKindName(FileKind kind);

struct AtomicWriteOptions {
  FileKind kind = FileKind::Any;  // Any: the extension decides (fileKindForExtension)
  bool durable = true;            // fsync the data and the folder before and after the rename
};

class AtomicFile {
public:
  // Resolves and checks the destination, sweeps stale temporaries beside it
  // and creates this write's temporary file. Creates missing parent folders.
  explicit AtomicFile(const std::filesystem::path& destination, AtomicWriteOptions options = {});
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // Where to write: by name (writers that open files themselves) or through
  // the descriptor (open for writing, positioned at 0).
  const std::filesystem::path& temporaryPath() const { return temporary_; }
  int descriptor() const { return fd_; }
  void write(std::string_view bytes);  // all of it, retrying short writes
  // The file that will be replaced: the destination with links followed.
  const std::filesystem::path& target() const { return target_; }

  // Makes the written temporary the destination. Throws on failure, leaving
  // the previous file unchanged and the temporary removed.
  void commit();

private:
  void discard();  // closes and removes the temporary unless committed
  [[noreturn]] void fail(const std::string& what, int error);

  std::filesystem::path destination_, target_, temporary_;
  AtomicWriteOptions options_;
  int fd_ = -1;
  int temporarySlot_ = -1;  // its TemporaryRegistry.h slot, for a second signal's clean-up
  bool committed_ = false;
  bool replacing_ = false;  // an existing target whose mode and owner are kept
  unsigned mode_ = 0, uid_ = 0, gid_ = 0;
};

// The whole of `contents` as the new `path`, through an AtomicFile.
void writeFileAtomically(const std::filesystem::path& path, std::string_view contents, AtomicWriteOptions options = {});

// The destination with symbolic links followed (at most 40), resolved against
// the working folder; the last component need not exist.
std::filesystem::path followLinks(const std::filesystem::path& destination);

// Removes stale SkinGraph temporaries in `folder` (dead process on this host,
// or older than `maxAgeSeconds`). Returns how many were removed. AtomicFile
// calls it on its folder (a scan of names; only matches are examined) on a
// process's first write there and at most once a minute after; exposed for
// tests and tools.
int sweepStaleTemporaries(const std::filesystem::path& folder, double maxAgeSeconds = 3600.0);

// This machine's name (gethostname), as temporaries, owner locks and stamped
// files record it; empty when the system does not say.
std::string hostName();

// True for names written by AtomicFile (".*.tmp-skg-*").
bool isSkinGraphTemporaryName(std::string_view filename);

}  // namespace skg
