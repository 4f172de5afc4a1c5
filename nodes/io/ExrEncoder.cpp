#include "ExrEncoder.h"

#include <libdeflate.h>

#include <algorithm>
#include <climits>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <stdexcept>

#include "HuffmanDeflate.h"
#include "nodes/common/Parallel.h"

namespace skg {

unsigned short floatToHalf(float f) {
  std::uint32_t x;
  std::memcpy(&x, &f, 4);
  const std::uint32_t sign = (x >> 16) & 0x8000u, a = x & 0x7FFFFFFFu;
  if (a >= 0x7F800000u) return static_cast<unsigned short>(sign | 0x7C00u | (a > 0x7F800000u ? 0x200u | ((a >> 13) & 0x3FFu) : 0u));
  if (a >= 0x477FF000u) return static_cast<unsigned short>(sign | 0x7C00u);  // 65520 and up round to infinity
  if (a < 0x38800000u) {  // below 2^-14: a subnormal half (or zero)
    if (a < 0x33000000u) return static_cast<unsigned short>(sign);  // below 2^-25: zero
    const std::uint32_t e = a >> 23, m = (a & 0x7FFFFFu) | 0x800000u;
    const std::uint32_t shift = 126u - e;  // 14..24
    std::uint32_t r = m >> shift;
    const std::uint32_t rest = m & ((1u << shift) - 1u), halfway = 1u << (shift - 1u);
    if (rest > halfway || (rest == halfway && (r & 1u))) ++r;
    return static_cast<unsigned short>(sign | r);
  }
  std::uint32_t r = (a - 0x38000000u) >> 13;  // exponent rebiased from 127 to 15
  const std::uint32_t rest = a & 0x1FFFu;
  if (rest > 0x1000u || (rest == 0x1000u && (r & 1u))) ++r;
  return static_cast<unsigned short>(sign | r);
}

namespace {

constexpr int kLinesPerChunk = 16;  // ZIP_COMPRESSION's chunk height
constexpr int kDeflateLevel = 1;

template <class T>
void putLE(std::vector<unsigned char>& out, T v) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));  // x86 and every platform Debian builds SkinGraph on are little-endian
  out.insert(out.end(), b, b + sizeof(T));
}

void putAttribute(std::vector<unsigned char>& out, const std::string& name, const std::string& type, const std::vector<unsigned char>& value) {
  out.insert(out.end(), name.begin(), name.end());
  out.push_back(0);
  out.insert(out.end(), type.begin(), type.end());
  out.push_back(0);
  putLE<std::int32_t>(out, static_cast<std::int32_t>(value.size()));
  out.insert(out.end(), value.begin(), value.end());
}

std::vector<std::string> channelNames(int channels) {
  switch (channels) {
    case 1: return {"Y"};
    case 2: return {"Y", "A"};
    case 3: return {"R", "G", "B"};
    default: return {"R", "G", "B", "A"};
  }
}

// A chunk's bytes: a slot of one buffer shared by all chunks (an image
// buffer, so a repeated save reuses its memory: ImageAllocator.h).
struct Chunk {
  unsigned char* data = nullptr;
  std::size_t size = 0;
};

// One chunk's scanlines in file order (channels sorted by name), then the
// ZIP predictor and deflate; the raw bytes when deflate does not shrink them.
//
// The predictor's first half holds every sample's even bytes: the low
// mantissa bytes, close to noise, where LZ77 matching finds nothing but
// costs most of the time, so they are coded as literals and runs
// (HuffmanDeflate.h), at 3-4 times libdeflate's speed and within 1 % of its
// size. The second half holds the exponent bytes, whose repeats LZ77 does
// find (11-22 % smaller on the face and height maps), so libdeflate codes
// it; both go into one zlib stream.
void encodeChunk(const cv::Mat& pixels, bool half, const std::vector<int>& order, int y0, int y1, libdeflate_compressor* z,
                 std::vector<unsigned char>& raw, std::vector<unsigned char>& split, Chunk& chunk) {
  const int w = pixels.cols, ch = pixels.channels();
  const std::size_t sampleBytes = half ? 2 : 4;
  raw.resize(std::size_t(y1 - y0) * w * ch * sampleBytes);
  unsigned char* o = raw.data();
  for (int y = y0; y < y1; ++y) {
    const float* row = pixels.ptr<float>(y);
    for (int c : order) {
      if (half) {
        for (int x = 0; x < w; ++x, o += 2) {
          const unsigned short h = floatToHalf(row[x * ch + c]);
          std::memcpy(o, &h, 2);
        }
      } else {
        for (int x = 0; x < w; ++x, o += 4) std::memcpy(o, &row[x * ch + c], 4);
      }
    }
  }
  const std::size_t n = raw.size();
  split.resize(n);
  // Alternate bytes into two halves, then each byte as the difference to the one before, + 128.
  unsigned char* t1 = split.data();
  unsigned char* t2 = split.data() + (n + 1) / 2;
  for (std::size_t i = 0; i + 1 < n; i += 2) {
    *t1++ = raw[i];
    *t2++ = raw[i + 1];
  }
  if (n % 2) *t1 = raw[n - 1];
  int previous = split[0];
  for (std::size_t i = 1; i < n; ++i) {
    const int d = int(split[i]) - previous + (128 + 256);
    previous = split[i];
    split[i] = static_cast<unsigned char>(d);
  }
  // The slot holds n bytes: the stream when it is smaller, else the raw bytes.
  std::size_t packed = 0;
  if (n > 8) {  // so both halves hold bytes, and there is room for the framing
    const std::size_t first = (n + 1) / 2;
    const std::size_t room = n - 1 - kZlibHeaderBytes - kZlibTrailerBytes;  // a stream is kept only when smaller than raw
    putZlibHeader(chunk.data);
    unsigned char* body = chunk.data + kZlibHeaderBytes;
    const std::size_t a = deflateLiteralsAndRuns(split.data(), first, false, body, room);
    const std::size_t b = a ? libdeflate_deflate_compress(z, split.data() + first, n - first, body + a, room - a) : 0;
    if (b) packed = static_cast<std::size_t>(putZlibTrailer(split.data(), n, body + a + b) - chunk.data);
  }
  if (packed == 0) {
    std::memcpy(chunk.data, raw.data(), n);
    chunk.size = n;
  } else {
    chunk.size = packed;
  }
}

}  // namespace

void encodeExr(const cv::Mat& pixels, bool half, const std::vector<std::pair<std::string, std::string>>& stringAttributes,
               const ByteSink& sink) {
  if (pixels.empty() || pixels.depth() != CV_32F || pixels.channels() < 1 || pixels.channels() > 4)
    throw std::invalid_argument("EXR: only float32 images of 1-4 channels can be encoded");
  const int w = pixels.cols, h = pixels.rows, ch = pixels.channels();
  const std::vector<std::string> names = channelNames(ch);
  std::vector<int> order(static_cast<std::size_t>(ch));
  for (int c = 0; c < ch; ++c) order[static_cast<std::size_t>(c)] = c;
  std::sort(order.begin(), order.end(), [&](int a, int b) { return names[static_cast<std::size_t>(a)] < names[static_cast<std::size_t>(b)]; });

  const int chunks = (h + kLinesPerChunk - 1) / kLinesPerChunk;
  std::vector<Chunk> parts(static_cast<std::size_t>(chunks));
  // Every chunk's slot: its raw size (a stream is kept only when smaller).
  const std::size_t slot = std::size_t(kLinesPerChunk) * w * ch * (half ? 2 : 4);
  cv::Mat storage(1, static_cast<int>(std::min<std::size_t>(slot * parts.size(), std::size_t(INT_MAX))), CV_8UC1);
  if (slot * parts.size() > std::size_t(INT_MAX)) throw std::invalid_argument("EXR: the image is too large for one file");
  for (std::size_t k = 0; k < parts.size(); ++k) parts[k].data = storage.ptr<unsigned char>() + k * slot;
  std::atomic<bool> failed{false};
  skg::parallelFor(cv::Range(0, chunks), [&](const cv::Range& r) {
    std::unique_ptr<libdeflate_compressor, void (*)(libdeflate_compressor*)> z(libdeflate_alloc_compressor(kDeflateLevel),
                                                                                libdeflate_free_compressor);
    if (!z) {
      failed = true;
      return;
    }
    std::vector<unsigned char> raw, split;
    for (int k = r.start; k < r.end; ++k)
      encodeChunk(pixels, half, order, k * kLinesPerChunk, std::min(h, (k + 1) * kLinesPerChunk), z.get(), raw, split,
                  parts[static_cast<std::size_t>(k)]);
  });
  if (failed) throw std::runtime_error("EXR: out of memory for the compressor");

  // The header: attributes in name order, as OpenEXR's own writer sorts them.
  std::map<std::string, std::pair<std::string, std::vector<unsigned char>>> attributes;
  {
    std::vector<unsigned char> list;
    for (int c : order) {
      const std::string& name = names[static_cast<std::size_t>(c)];
      list.insert(list.end(), name.begin(), name.end());
      list.push_back(0);
      putLE<std::int32_t>(list, half ? 1 : 2);  // pixel type: HALF or FLOAT
      list.insert(list.end(), {0, 0, 0, 0});    // pLinear and reserved
      putLE<std::int32_t>(list, 1);             // x sampling
      putLE<std::int32_t>(list, 1);             // y sampling
    }
    list.push_back(0);
    attributes["channels"] = {"chlist", list};
  }
  attributes["compression"] = {"compression", {3}};  // ZIP_COMPRESSION
  std::vector<unsigned char> window;
  for (std::int32_t v : {0, 0, w - 1, h - 1}) putLE(window, v);
  attributes["dataWindow"] = {"box2i", window};
  attributes["displayWindow"] = {"box2i", window};
  attributes["lineOrder"] = {"lineOrder", {0}};  // INCREASING_Y
  std::vector<unsigned char> one, centre;
  putLE(one, 1.0f);
  putLE(centre, 0.0f);
  putLE(centre, 0.0f);
  attributes["pixelAspectRatio"] = {"float", one};
  attributes["screenWindowCenter"] = {"v2f", centre};
  attributes["screenWindowWidth"] = {"float", one};
  bool longNames = false;
  for (const auto& [key, value] : stringAttributes) {
    if (key.empty() || value.empty() || attributes.count(key)) continue;
    attributes[key] = {"string", std::vector<unsigned char>(value.begin(), value.end())};
  }
  for (const auto& [key, value] : attributes) longNames = longNames || key.size() > 31;

  std::vector<unsigned char> head;
  head.insert(head.end(), {0x76, 0x2F, 0x31, 0x01});
  putLE<std::uint32_t>(head, 2u | (longNames ? 0x400u : 0u));
  for (const auto& [key, value] : attributes) putAttribute(head, key, value.first, value.second);
  head.push_back(0);
  std::uint64_t at = head.size() + 8 * parts.size();
  for (const Chunk& c : parts) {
    putLE<std::uint64_t>(head, at);
    at += 8 + c.size;
  }
  sink(head.data(), head.size());
  for (std::size_t k = 0; k < parts.size(); ++k) {
    std::vector<unsigned char> prefix;
    putLE<std::int32_t>(prefix, static_cast<std::int32_t>(k * kLinesPerChunk));
    putLE<std::int32_t>(prefix, static_cast<std::int32_t>(parts[k].size));
    sink(prefix.data(), prefix.size());
    sink(parts[k].data, parts[k].size);
  }
}

std::vector<unsigned char> encodeExr(const cv::Mat& pixels, bool half, const std::vector<std::pair<std::string, std::string>>& stringAttributes) {
  std::vector<unsigned char> out;
  encodeExr(pixels, half, stringAttributes, [&](const unsigned char* b, std::size_t n) { out.insert(out.end(), b, b + n); });
  return out;
}

}  // namespace skg
