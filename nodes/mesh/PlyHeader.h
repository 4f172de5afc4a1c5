#pragma once
// A PLY file's header, read and checked before Assimp sees the file: the
// element counts a header declares must fit in the bytes that follow it.
// Assimp allocates for the declared counts first, so a header claiming
// 2,000,000,000 vertices in a 200-byte file would exhaust memory; here it is
// refused at once with both numbers.

#include <cstdint>
#include <filesystem>
#include <string>

namespace skg {

struct PlyHeaderSummary {
  bool binary = false;
  std::uint64_t headerBytes = 0;
  std::uint64_t minimumBodyBytes = 0;  // the smallest body the declared elements fit in
  std::uint64_t vertices = 0, faces = 0;
};

// Throws std::runtime_error naming the file when the header is malformed or
// declares more than the file can hold.
PlyHeaderSummary checkPlyHeader(const std::filesystem::path& path);

}  // namespace skg
