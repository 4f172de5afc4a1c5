#include "NodeHash.h"

#include <algorithm>
#include <fstream>

#include "ComputeContext.h"

namespace skg {
namespace {

// A regular file's bytes, read in chunks (an input can be a 100 MB photo set).
// An unreadable file hashes as such: the node's own read reports the error.
void appendContent(Hasher& h, const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) {
    h.append(std::string_view("unreadable"));
    return;
  }
  std::vector<char> chunk(1 << 20);
  std::uint64_t total = 0;
  while (in) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    const auto got = static_cast<std::size_t>(in.gcount());
    h.append(chunk.data(), got);
    total += got;
  }
  h.append(total);
}

void fingerprintEntry(Hasher& h, const std::filesystem::path& p, FingerprintMode mode) {
  std::error_code ec;
  const auto st = std::filesystem::status(p, ec);
  if (ec || !std::filesystem::exists(st)) {
    h.append(std::string_view("missing"));
    return;
  }
  h.append(static_cast<std::uint64_t>(std::filesystem::is_directory(st) ? 1 : 0));
  if (mode == FingerprintMode::Content) {
    if (std::filesystem::is_regular_file(st)) appendContent(h, p);
    return;
  }
  const auto size = std::filesystem::is_regular_file(st) ? std::filesystem::file_size(p, ec) : 0;
  h.append(static_cast<std::uint64_t>(ec ? 0 : size));
  const auto mtime = std::filesystem::last_write_time(p, ec);
  h.append(static_cast<std::int64_t>(ec ? 0 : mtime.time_since_epoch().count()));
}

}  // namespace

void fingerprintPath(Hasher& h, const std::filesystem::path& path, bool folder, FingerprintMode mode) {
  std::error_code ec;
  if (mode == FingerprintMode::Stat) {
    const std::filesystem::path abs = std::filesystem::absolute(path, ec);
    h.append(std::string_view((ec ? path : abs).string()));
  } else {
    h.append(std::string_view("content"));
  }
  fingerprintEntry(h, path, mode);
  if (!folder && !std::filesystem::is_directory(path, ec)) return;
  // A folder parameter may name a file inside the folder (a lights.json):
  // the files beside it are inputs too.
  const std::filesystem::path dir = std::filesystem::is_directory(path, ec) ? path : path.parent_path();
  std::vector<std::filesystem::path> entries;
  for (const auto& e : std::filesystem::directory_iterator(dir.empty() ? "." : dir, ec)) entries.push_back(e.path());
  std::sort(entries.begin(), entries.end());
  h.append(static_cast<std::uint64_t>(entries.size()));
  for (const auto& e : entries) {
    h.append(std::string_view(e.filename().string()));
    fingerprintEntry(h, e, mode);
  }
}

namespace {

// Inputs in a canonical order, so link insertion order does not matter.
void appendInputs(Hasher& h, const std::vector<InputHash>& inputs) {
  std::vector<const InputHash*> sorted;
  for (const InputHash& in : inputs) sorted.push_back(&in);
  std::sort(sorted.begin(), sorted.end(), [](const InputHash* a, const InputHash* b) {
    return std::tie(a->link->toPort, a->link->key) < std::tie(b->link->toPort, b->link->key);
  });
  h.append(static_cast<std::uint64_t>(sorted.size()));
  for (const InputHash* in : sorted) {
    h.append(std::string_view(in->link->toPort));
    h.append(std::string_view(in->link->key));
    h.append(in->sourceHash);
    h.append(std::string_view(in->link->fromPort));
  }
}

}  // namespace

Hash128 hashBypassedNode(const GraphNode& node, const std::vector<InputHash>& passedThrough) {
  Hasher h;
  h.append(std::string_view("skingraph-bypassed-node"));
  h.append(std::string_view(node.type->name));
  h.append(static_cast<std::int64_t>(node.type->version));
  appendInputs(h, passedThrough);
  return h.finish();
}

Hash128 hashNode(const GraphNode& node, const std::vector<InputHash>& inputs, const std::filesystem::path& baseDir,
                 const std::filesystem::path& outputDir, FingerprintMode mode) {
  Hasher h;
  h.append(std::string_view("skingraph-node"));
  h.append(std::string_view(node.type->name));
  h.append(static_cast<std::int64_t>(node.type->version));
  for (const auto& [name, value] : node.params.values()) {
    h.append(std::string_view(name));
    const ParamSpec* spec = node.type->findParam(name);
    const bool readFile = spec && spec->type == ParamType::FilePath && spec->fileRole != FileRole::Write;
    if (readFile && mode == FingerprintMode::Content) {
      // Where the file is mounted is not what it holds: only its name (the
      // extension picks a reader) and, below, its bytes.
      h.append(std::string_view(std::filesystem::path(std::get<std::string>(value)).filename().string()));
    } else {
      hashParam(h, value);
    }
    if (!spec || spec->type != ParamType::FilePath) continue;
    const std::string& path = std::get<std::string>(value);
    if (path.empty()) continue;
    if (spec->fileRole == FileRole::Write) {
      std::error_code ec;
      h.append(std::string_view(std::filesystem::absolute(resolveAgainst(outputDir, path), ec).string()));
    } else {
      fingerprintPath(h, resolveAgainst(baseDir, path), spec->fileRole == FileRole::ReadFolder, mode);
    }
  }
  appendInputs(h, inputs);
  return h.finish();
}

Hash128 valueHash(const Hash128& node, std::size_t output) {
  Hasher h;
  h.append(std::string_view("value"));
  h.append(node);
  h.append(static_cast<std::uint64_t>(output));
  return h.finish();
}

}  // namespace skg
