#pragma once
// How a node's content hash is formed (Runtime.h, "Identity").

#include <filesystem>
#include <vector>

#include "Graph.h"
#include "Hash.h"

namespace skg {

struct InputHash {
  const Link* link;
  Hash128 sourceHash;
};

// How files read by a node enter its hash.
//  - Stat (default): absolute path, size and modification time. Cheap (one
//    stat per file), and what a single machine needs.
//  - Content: the bytes of each file, not its path or time. Machines that
//    mount the same data at different paths (a farm, a studio's workstations)
//    then share cache entries; a copied or touched file with the same bytes
//    keeps its hash. Costs a read of every input file per cook.
enum class FingerprintMode { Stat, Content };

// Type name and version, every parameter (with files fingerprinted by their
// role), and the hashes of the nodes feeding each input with their port names.
Hash128 hashNode(const GraphNode& node, const std::vector<InputHash>& inputs, const std::filesystem::path& baseDir,
                 const std::filesystem::path& outputDir, FingerprintMode mode = FingerprintMode::Stat);

// A bypassed node's hash (Bypass.h): its type, the bypass and the inputs it
// passes through; its parameters do nothing while it is bypassed.
Hash128 hashBypassedNode(const GraphNode& node, const std::vector<InputHash>& passedThrough);

// The content hash of one output's value: its node's hash and the output's
// index (what ComputeContext::inputHash() gives a consumer).
Hash128 valueHash(const Hash128& node, std::size_t output);

// A file by its fingerprint (see FingerprintMode); a folder by its entries'
// names and fingerprints (not recursive; a file named as a folder parameter
// brings the entries of its own folder); a missing path hashes as missing.
void fingerprintPath(Hasher& h, const std::filesystem::path& path, bool folder, FingerprintMode mode = FingerprintMode::Stat);

}  // namespace skg
