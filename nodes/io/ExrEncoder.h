#pragma once
// SkinGraph's own OpenEXR writer: single-part scanline files with ZIP
// compression, every 16-line chunk prepared and deflated in parallel.
//
// Why not OpenEXR's writer: Debian 12's OpenEXR 3.1 deflates with zlib,
// about 1.1 s for the 4096x2048 float face map on this machine whatever the
// level (the filtered float data is close to noise, so zlib's speed barely
// depends on it). Chunks are independent, so they spread over every core,
// and each chunk's two predictor halves are deflated by what suits them:
// the low (mantissa) bytes as Huffman literals and runs (HuffmanDeflate.h),
// the high (exponent) bytes by libdeflate's level 1 (Debian's libdeflate0),
// whose matches find their repeats. The face map saves in 0.33 s instead of
// 0.44 s with libdeflate alone, at 74.5 MB against 74.1 MB (the height map
// 26.5 MB against 24.3 MB).

// What is written (OpenEXR file layout, "Technical Introduction" and
// "OpenEXR File Layout"): magic and version 2 (scanline, single part); the
// required attributes (channels, compression = ZIP, dataWindow and
// displayWindow = the image, lineOrder = increasing Y, pixelAspectRatio 1,
// screenWindowCenter 0 0, screenWindowWidth 1) and any string attributes
// given; the offset table; then per chunk of 16 scanlines its first y, its
// size and its data. A chunk's data is its scanlines, channels in name
// order (B, G, R... as the format requires), samples little-endian, with
// the ZIP predictor (bytes split in two halves of alternate bytes, then
// differences + 128) and zlib framing, or the raw bytes where deflate would
// not make them smaller (readers tell by the size, as the format defines).
// Channels are named Y (one), Y A (two), R G B (three) and R G B A (four).
// Half samples are converted with round-to-nearest-even (IEEE 754),
// overflow to infinity and NaN kept a NaN.

#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "ByteSink.h"

namespace skg {

// 1-4 channel float32 pixels, stored as float or half. Throws
// std::invalid_argument for anything else.
void encodeExr(const cv::Mat& pixels, bool half, const std::vector<std::pair<std::string, std::string>>& stringAttributes,
               const ByteSink& sink);
std::vector<unsigned char> encodeExr(const cv::Mat& pixels, bool half,
                                     const std::vector<std::pair<std::string, std::string>>& stringAttributes);

// IEEE 754 binary16 bits of f, rounded to nearest even.
unsigned short floatToHalf(float f);

}  // namespace skg
