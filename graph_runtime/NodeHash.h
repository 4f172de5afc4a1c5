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

// Type name and version, every parameter (with files fingerprinted by their
// role), and the hashes of the nodes feeding each input with their port names.
Hash128 hashNode(const GraphNode& node, const std::vector<InputHash>& inputs, const std::filesystem::path& baseDir,
                 const std::filesystem::path& outputDir);

// Path, size and modification time of a file; a folder by its entries' names,
// sizes and times (not recursive; a file named as a folder parameter brings
// the entries of its own folder); a missing path hashes as missing.
void fingerprintPath(Hasher& h, const std::filesystem::path& path, bool folder);

}  // namespace skg
