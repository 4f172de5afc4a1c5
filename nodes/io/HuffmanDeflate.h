#pragma once
// A zlib stream (RFC 1950) of deflate blocks (RFC 1951) that code bytes as
// Huffman literals and runs of one byte as matches at distance 1 (zlib's
// Z_RLE strategy), never searching for longer-range repeats.
//
// Why: the ZIP predictor's output for float32 images (the face map as float
// EXR) is close to noise in its low mantissa bytes and highly skewed in its
// exponent bytes, plus runs where the map is flat. LZ77 matching finds
// little else, but costs most of a deflater's time: libdeflate's fastest
// level runs at about 117 MB/s per core on the face map's chunks. Coding
// literals and runs is one pass to count them and one to emit their codes,
// several times faster, and the result is an ordinary zlib stream that
// zlib, libdeflate and so every OpenEXR reader inflate.
//
// Each block gets its own dynamic code (the caller chooses where blocks end,
// e.g. at the ZIP predictor's two halves, whose statistics differ); code
// lengths are limited to 15 bits as deflate requires.

#include <cstddef>
#include <span>

namespace skg {

// Writes data[0, n) into out as one zlib stream, one dynamic Huffman block
// per range ending at each of blockEnds (increasing, the last equal to n),
// and returns its size. The size is known exactly before anything is
// written: when n is 0 or the stream would need more than capacity bytes,
// nothing is written and the answer is 0.
std::size_t zlibLiteralsAndRuns(const unsigned char* data, std::size_t n, std::span<const std::size_t> blockEnds,
                                unsigned char* out, std::size_t capacity);

// Raw deflate (no zlib header or checksum): data[0, n) as one block. When
// final is false the block is followed by an empty stored block, so the
// output ends on a byte boundary and another deflater's blocks can follow
// it in the same stream (distances never reach back into it, since that
// deflater starts afresh). Returns the size, or 0 as above.
std::size_t deflateLiteralsAndRuns(const unsigned char* data, std::size_t n, bool final, unsigned char* out, std::size_t capacity);

// zlib's framing around raw deflate data (RFC 1950): a 2-byte header
// (deflate, 32 KiB window, fastest level), and after the deflate data the
// big-endian Adler-32 of the uncompressed bytes. For streams put together
// from several deflaters' blocks, as the EXR writer's chunks are.
constexpr std::size_t kZlibHeaderBytes = 2, kZlibTrailerBytes = 4;
void putZlibHeader(unsigned char* out);
// Writes the trailer for data[0, n) at out; returns the end of the stream.
unsigned char* putZlibTrailer(const unsigned char* data, std::size_t n, unsigned char* out);

// Deflate code lengths for symbols with these counts, none longer than
// maxLength (<= 15): optimal Huffman lengths when they fit, else those of
// the counts halved until they fit. Symbols with count 0 get length 0,
// except that a code always has at least two symbols (a lone one gets a
// partner), so that every code is complete as inflaters require.
void limitedCodeLengths(const unsigned* counts, int symbols, int maxLength, unsigned char* lengths);

}  // namespace skg
