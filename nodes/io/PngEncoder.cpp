#include "PngEncoder.h"

#include <zlib.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "nodes/common/Parallel.h"

namespace skg {
namespace {

constexpr std::size_t kStripBytes = std::size_t(1) << 20;

void putU32(std::vector<unsigned char>& out, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out.push_back(static_cast<unsigned char>(v >> s));
}

void putChunk(std::vector<unsigned char>& out, const char type[4], const unsigned char* data, std::size_t size) {
  putU32(out, static_cast<std::uint32_t>(size));
  const std::size_t at = out.size();
  out.insert(out.end(), type, type + 4);
  if (size) out.insert(out.end(), data, data + size);
  putU32(out, static_cast<std::uint32_t>(crc32(0, out.data() + at, static_cast<uInt>(size + 4))));
}

void putChunk(std::vector<unsigned char>& out, const char type[4], const std::vector<unsigned char>& data) {
  putChunk(out, type, data.data(), data.size());
}

std::vector<unsigned char> be32(std::initializer_list<std::uint32_t> values) {
  std::vector<unsigned char> b;
  for (std::uint32_t v : values) putU32(b, v);
  return b;
}

// One row of samples, big-endian as PNG stores them.
void quantiseRow(const float* in, std::size_t samples, int bits, unsigned char* out) {
  if (bits == 8) {
    for (std::size_t i = 0; i < samples; ++i) out[i] = static_cast<unsigned char>(std::lround(std::clamp(in[i], 0.0f, 1.0f) * 255.0f));
  } else {
    for (std::size_t i = 0; i < samples; ++i) {
      const auto v = static_cast<std::uint16_t>(std::lround(std::clamp(in[i], 0.0f, 1.0f) * 65535.0f));
      out[2 * i] = static_cast<unsigned char>(v >> 8);
      out[2 * i + 1] = static_cast<unsigned char>(v & 0xFF);
    }
  }
}

// A filtered byte's weight in the choice: its magnitude as a signed byte
// (libpng's "minimum sum of absolute differences" heuristic).
inline std::uint32_t magnitude(unsigned char v) { return static_cast<std::uint32_t>(std::abs(int(static_cast<signed char>(v)))); }

inline unsigned char paeth(int a, int b, int c) {
  const int pa = std::abs(b - c), pb = std::abs(a - c), pc = std::abs(a + b - 2 * c);
  return static_cast<unsigned char>((pa <= pb && pa <= pc) ? a : (pb <= pc ? b : c));
}

// The five PNG filters of `cur` against `up` (bpp bytes per pixel); writes
// the filter byte and the filtered row with the least sum of magnitudes.
// One pass computes every filter and its sum; the first pixel (no left
// neighbour) is done apart so the main loop has no branch on the index.
void filterRow(const unsigned char* cur, const unsigned char* up, std::size_t n, std::size_t bpp, unsigned char* scratch,
               unsigned char* out) {
  unsigned char* sub = scratch;
  unsigned char* vert = scratch + n;
  unsigned char* avg = scratch + 2 * n;
  unsigned char* pae = scratch + 3 * n;
  std::uint32_t sums[5] = {0, 0, 0, 0, 0};
  const std::size_t head = std::min(bpp, n);
  for (std::size_t i = 0; i < head; ++i) {
    const int x = cur[i], b = up[i];
    sub[i] = static_cast<unsigned char>(x);
    vert[i] = static_cast<unsigned char>(x - b);
    avg[i] = static_cast<unsigned char>(x - (b >> 1));
    pae[i] = static_cast<unsigned char>(x - paeth(0, b, 0));
  }
  for (std::size_t i = head; i < n; ++i) {
    const int x = cur[i], a = cur[i - bpp], b = up[i], c = up[i - bpp];
    sub[i] = static_cast<unsigned char>(x - a);
    vert[i] = static_cast<unsigned char>(x - b);
    avg[i] = static_cast<unsigned char>(x - ((a + b) >> 1));
    pae[i] = static_cast<unsigned char>(x - paeth(a, b, c));
  }
  for (std::size_t i = 0; i < n; ++i) {
    sums[0] += magnitude(cur[i]);
    sums[1] += magnitude(sub[i]);
    sums[2] += magnitude(vert[i]);
    sums[3] += magnitude(avg[i]);
    sums[4] += magnitude(pae[i]);
  }
  int chosen = 0;
  for (int f = 1; f < 5; ++f)
    if (sums[f] < sums[chosen]) chosen = f;
  const unsigned char* rows[5] = {cur, sub, vert, avg, pae};
  out[0] = static_cast<unsigned char>(chosen);
  std::memcpy(out + 1, rows[chosen], n);
}

// A strip's deflate output goes to its slot of one buffer shared by all
// strips (an image buffer: a repeated save reuses it, ImageAllocator.h).
struct Strip {
  unsigned char* slot = nullptr;
  std::size_t capacity = 0, size = 0;
  uLong adler = 1;
  uLong crc = 0;  // of "IDAT", the zlib header for the first strip, and the deflate data
  std::size_t filteredBytes = 0;
  std::string error;
};

void encodeStrip(const cv::Mat& pixels, int bits, int y0, int y1, bool first, bool last, Strip& strip) {
  const std::size_t samples = std::size_t(pixels.cols) * pixels.channels();
  const std::size_t rowBytes = samples * (bits / 8), bpp = std::size_t(pixels.channels()) * (bits / 8);
  std::vector<unsigned char> above(rowBytes, 0), current(rowBytes), scratch(4 * rowBytes);
  std::vector<unsigned char> filtered(std::size_t(y1 - y0) * (rowBytes + 1));
  if (y0 > 0) quantiseRow(pixels.ptr<float>(y0 - 1), samples, bits, above.data());
  for (int y = y0; y < y1; ++y) {
    quantiseRow(pixels.ptr<float>(y), samples, bits, current.data());
    filterRow(current.data(), above.data(), rowBytes, bpp, scratch.data(), filtered.data() + std::size_t(y - y0) * (rowBytes + 1));
    std::swap(above, current);
  }
  strip.filteredBytes = filtered.size();
  strip.adler = adler32(1, filtered.data(), static_cast<uInt>(filtered.size()));
  z_stream z{};
  if (deflateInit2(&z, 1, Z_DEFLATED, -15, 8, Z_RLE) != Z_OK) {
    strip.error = "deflateInit2 failed";
    return;
  }
  z.next_in = filtered.data();
  z.avail_in = static_cast<uInt>(filtered.size());
  z.next_out = strip.slot;
  z.avail_out = static_cast<uInt>(strip.capacity);
  const int rc = deflate(&z, last ? Z_FINISH : Z_SYNC_FLUSH);
  if (rc != (last ? Z_STREAM_END : Z_OK) || z.avail_in != 0) strip.error = "deflate did not complete";
  strip.size = z.total_out;
  deflateEnd(&z);
  static const unsigned char kIdat[4] = {'I', 'D', 'A', 'T'}, kZlibHeader[2] = {0x78, 0x01};
  strip.crc = crc32(0, kIdat, 4);
  if (first) strip.crc = crc32(strip.crc, kZlibHeader, 2);  // (a null buffer would reset the CRC)
  strip.crc = crc32(strip.crc, strip.slot, static_cast<uInt>(strip.size));
}

// deflate's bound for a strip of `bytes` under Z_RLE at level 1 plus the sync flush.
std::size_t stripCapacity(std::size_t bytes) {
  z_stream z{};
  if (deflateInit2(&z, 1, Z_DEFLATED, -15, 8, Z_RLE) != Z_OK) throw std::runtime_error("PNG: deflateInit2 failed");
  const std::size_t bound = deflateBound(&z, static_cast<uLong>(bytes)) + 16;
  deflateEnd(&z);
  return bound;
}

}  // namespace

void encodePng(const cv::Mat& pixels, int bits, const PngMetadata& metadata, const ByteSink& sink) {
  if (pixels.empty() || pixels.depth() != CV_32F || pixels.channels() < 1 || pixels.channels() > 4)
    throw std::invalid_argument("PNG: only float32 images of 1-4 channels can be encoded");
  if (bits != 8 && bits != 16) throw std::invalid_argument("PNG: 8 or 16 bits per sample");
  const std::size_t rowBytes = std::size_t(pixels.cols) * pixels.channels() * (bits / 8);
  const int rowsPerStrip = static_cast<int>(std::max<std::size_t>(1, kStripBytes / rowBytes));
  const int strips = (pixels.rows + rowsPerStrip - 1) / rowsPerStrip;
  std::vector<Strip> parts(static_cast<std::size_t>(strips));
  const std::size_t capacity = stripCapacity(std::size_t(rowsPerStrip) * (rowBytes + 1));
  if (capacity * parts.size() > std::size_t(INT_MAX)) throw std::invalid_argument("PNG: the image is too large for one file");
  cv::Mat storage(1, static_cast<int>(capacity * parts.size()), CV_8UC1);
  for (std::size_t s = 0; s < parts.size(); ++s) {
    parts[s].slot = storage.ptr<unsigned char>() + s * capacity;
    parts[s].capacity = capacity;
  }
  skg::parallelFor(cv::Range(0, strips), [&](const cv::Range& r) {
    for (int s = r.start; s < r.end; ++s)
      encodeStrip(pixels, bits, s * rowsPerStrip, std::min(pixels.rows, (s + 1) * rowsPerStrip), s == 0, s + 1 == strips,
                  parts[static_cast<std::size_t>(s)]);
  });
  uLong adler = 1;
  for (const Strip& s : parts) {
    if (!s.error.empty()) throw std::runtime_error("PNG: " + s.error);
    adler = adler32_combine(adler, s.adler, static_cast<z_off_t>(s.filteredBytes));
  }

  static const unsigned char kColourType[5] = {0, 0, 4, 2, 6};  // by channel count: gray, gray+alpha, RGB, RGBA
  std::vector<unsigned char> head;
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  head.insert(head.end(), kSignature, kSignature + 8);
  std::vector<unsigned char> ihdr = be32({static_cast<std::uint32_t>(pixels.cols), static_cast<std::uint32_t>(pixels.rows)});
  ihdr.insert(ihdr.end(), {static_cast<unsigned char>(bits), kColourType[pixels.channels()], 0, 0, 0});
  putChunk(head, "IHDR", ihdr);
  if (metadata.srgb) {
    // sRGB (perceptual intent) with the gAMA and cHRM that PNG 1.2 says go with it.
    putChunk(head, "gAMA", be32({45455}));
    const unsigned char intent = 0;
    putChunk(head, "sRGB", &intent, 1);
    putChunk(head, "cHRM", be32({31270, 32900, 64000, 33000, 30000, 60000, 15000, 6000}));
  } else {
    putChunk(head, "gAMA", be32({100000}));
  }
  for (const auto& [key, value] : metadata.text) {
    if (key.empty() || key.size() > 79 || value.empty()) continue;
    std::vector<unsigned char> body(key.begin(), key.end());
    body.push_back(0);
    body.insert(body.end(), value.begin(), value.end());
    putChunk(head, "tEXt", body);
  }
  sink(head.data(), head.size());
  // One IDAT per strip: the zlib header goes before the first strip's
  // deflate data and the combined Adler-32 after the last; each strip's CRC
  // was computed with its data, the last one's is extended by the checksum.
  for (std::size_t s = 0; s < parts.size(); ++s) {
    const bool first = s == 0, last = s + 1 == parts.size();
    std::vector<unsigned char> prefix = be32({static_cast<std::uint32_t>(parts[s].size + (first ? 2 : 0) + (last ? 4 : 0))});
    prefix.insert(prefix.end(), {'I', 'D', 'A', 'T'});
    if (first) prefix.insert(prefix.end(), {0x78, 0x01});  // deflate, 32 KiB window, fastest level; (0x7801 % 31) == 0
    sink(prefix.data(), prefix.size());
    sink(parts[s].slot, parts[s].size);
    uLong crc = parts[s].crc;
    std::vector<unsigned char> suffix;
    if (last) {
      suffix = be32({static_cast<std::uint32_t>(adler)});
      crc = crc32(crc, suffix.data(), 4);
    }
    const std::vector<unsigned char> crcBytes = be32({static_cast<std::uint32_t>(crc)});
    suffix.insert(suffix.end(), crcBytes.begin(), crcBytes.end());
    sink(suffix.data(), suffix.size());
  }
  std::vector<unsigned char> tail;
  putChunk(tail, "IEND", nullptr, 0);
  sink(tail.data(), tail.size());
}

std::vector<unsigned char> encodePng(const cv::Mat& pixels, int bits, const PngMetadata& metadata) {
  std::vector<unsigned char> out;
  encodePng(pixels, bits, metadata, [&](const unsigned char* b, std::size_t n) { out.insert(out.end(), b, b + n); });
  return out;
}

}  // namespace skg
