#include "PlyHeader.h"

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace skg {
namespace {

// Bytes of a PLY scalar type in a binary body; 0 for an unknown name.
unsigned scalarBytes(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::uint64_t minBinaryBytes = 0;  // per element: fixed properties, and each list's count field
  std::uint64_t properties = 0;
};

}  // namespace

PlyHeaderSummary checkPlyHeader(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(name + ": cannot be read");
  constexpr std::uint64_t kMaxHeader = 1 << 16;
  std::string line;
  std::vector<Element> elements;
  PlyHeaderSummary s;
  bool ended = false, magic = false;
  while (!ended && s.headerBytes < kMaxHeader && std::getline(in, line)) {
    s.headerBytes += line.size() + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string w;
    words >> w;
    if (!magic) {
      if (w != "ply") throw std::runtime_error(name + ": not a PLY file (no \"ply\" line)");
      magic = true;
    } else if (w == "format") {
      std::string f;
      words >> f;
      s.binary = f != "ascii";
    } else if (w == "element") {
      Element e;
      std::string count;
      words >> e.name >> count;
      std::size_t used = 0;
      try {
        e.count = std::stoull(count, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != count.size() || count.front() == '-')
        throw std::runtime_error(name + ": element '" + e.name + "' has no valid count ('" + count + "')");
      elements.push_back(e);
    } else if (w == "property") {
      if (elements.empty()) throw std::runtime_error(name + ": a property before any element");
      std::string type;
      words >> type;
      Element& e = elements.back();
      ++e.properties;
      if (type == "list") {
        std::string countType;
        words >> countType;
        e.minBinaryBytes += scalarBytes(countType);  // an empty list still stores its count
      } else {
        e.minBinaryBytes += scalarBytes(type);
      }
    } else if (w == "end_header") {
      ended = true;
    }
  }
  if (!ended) throw std::runtime_error(name + ": the PLY header has no end_header in its first 64 KiB");
  std::error_code ec;
  const std::uint64_t fileBytes = std::filesystem::file_size(path, ec);
  const std::uint64_t body = fileBytes > s.headerBytes ? fileBytes - s.headerBytes : 0;
  for (const Element& e : elements) {
    // ASCII: at least one digit and one separator per property.
    const std::uint64_t per = s.binary ? e.minBinaryBytes : 2 * e.properties;
    const std::uint64_t need = per == 0 ? 0 : e.count > (UINT64_MAX - s.minimumBodyBytes) / per ? UINT64_MAX : e.count * per;
    s.minimumBodyBytes = need > UINT64_MAX - s.minimumBodyBytes ? UINT64_MAX : s.minimumBodyBytes + need;
    if (e.name == "vertex") s.vertices = e.count;
    if (e.name == "face") s.faces = e.count;
  }
  if (s.minimumBodyBytes > body) {
    std::string declared;
    for (const Element& e : elements) declared += (declared.empty() ? "" : ", ") + std::to_string(e.count) + " " + e.name;
    throw std::runtime_error(name + ": the header declares " + declared + " (at least " + std::to_string(s.minimumBodyBytes) +
                             " bytes), but only " + std::to_string(body) + " bytes follow it: the file is truncated or its header is wrong");
  }
  return s;
}

}  // namespace skg
