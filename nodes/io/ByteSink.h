#pragma once
// Where an encoder hands a file's bytes, in order: straight to a file (no
// copy of the whole of it in memory) or into a buffer.

#include <cstddef>
#include <functional>

namespace skg {

using ByteSink = std::function<void(const unsigned char* bytes, std::size_t size)>;

}  // namespace skg
