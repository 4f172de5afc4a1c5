#pragma once
// SkinGraph's own PNG encoder: filtering and deflate in parallel strips, so
// a 4096x2048 16-bit normal map is written at close to memory speed on any
// core count (OpenImageIO's writer, through libpng, filters and deflates on
// one thread at zlib's default level: 2.1 s for that map here).
//
// How (PNG 1.2 / ISO 15948 and RFC 1950/1951):
//  - rows are cut into strips of about 1 MiB of samples (a fixed number of
//    rows that depends on the width only, so the bytes do not depend on the
//    thread count);
//  - each strip quantises its rows (and the one above, for the Up, Average
//    and Paeth filters), picks each row's filter by the usual minimum sum of
//    absolute differences, and deflates them on its own;
//  - a strip ends with a sync flush (byte-aligned, not final) and the last
//    with the final block, so the strips concatenate into one zlib stream;
//    the Adler-32 checksums are combined in order (adler32_combine).
// Deflate runs at level 1 with the run-length strategy (zlib's Z_RLE): on
// the face normal map it is 2.5 times faster than the default strategy at
// the same level and 2 % larger than level 6 (34.7 MB against 34.0 MB),
// because the filtered samples of a grown map are close to noise and long
// matches are rare; flat maps (masks, ID maps) still compress well, runs
// being what they hold.
//
// Pixels are quantised from float in [0, 1] to round(v * max) clamped, as
// OpenImageIO does, so files decode to the same integers as before.

#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "ByteSink.h"

namespace skg {

struct PngMetadata {
  bool srgb = false;  // sRGB chunk (and gAMA/cHRM for old readers); otherwise gAMA 1.0 (linear)
  std::vector<std::pair<std::string, std::string>> text;  // tEXt chunks, key (1-79 Latin-1 characters) and value
};

// Encodes 1-4 channel float32 pixels (channel order as stored: gray,
// gray+alpha, RGB or RGBA) at 8 or 16 bits per sample, handing the file's
// bytes to `sink` in order. Throws std::invalid_argument for anything else.
void encodePng(const cv::Mat& pixels, int bitsPerSample, const PngMetadata& metadata, const ByteSink& sink);
std::vector<unsigned char> encodePng(const cv::Mat& pixels, int bitsPerSample, const PngMetadata& metadata);

}  // namespace skg
