#pragma once
// Reading and writing image files, as plain functions on
// cv::Mat so they are usable (and tested) without the graph.
//
// Conventions: in memory, images are float32, linear, channels in file order
// (R, G, B, A: never OpenCV's BGR), row 0 at the top of the picture, alpha
// straight (unassociated), as PNG and glTF store it: files are read and
// written as stored, with no multiplication or division by alpha. PNG and EXR
// are written by SkinGraph's own parallel encoders (PngEncoder.h,
// ExrEncoder.h); every other format, and every read, goes through the codec
// module (ImageCodec.h).

#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace skg {

enum class ColorSpace { Auto, Linear, SRGB };
enum class BitDepth { Auto, U8, U16, Half, Float };

struct ImageReadInfo {
  int fileBits = 0;            // bits per channel in the file (8, 16, 32...)
  bool fileIsFloat = false;
  std::string formatName;      // "png", "openexr", ...
};

// Reads any format OpenImageIO reads into float32, 1-4 channels. With Auto,
// integer files are taken as sRGB-encoded and float files as linear. Throws
// std::runtime_error naming the file (missing, unreadable, truncated or damaged,
// non-finite pixels, or a declared size whose float32 pixels would exceed
// `maxBytes`: checked from the header, before anything is allocated; 0 means
// graph_runtime/CostLimits.h's defaultMaxBytes()).
cv::Mat readImageFile(const std::filesystem::path& path, ColorSpace colorSpace, ImageReadInfo* info = nullptr, double maxBytes = 0.0);

struct ImageWriteOptions {
  BitDepth bitDepth = BitDepth::Auto;  // Auto: 8 for JPEG, 16 for PNG/TIFF, half for EXR
  ColorSpace colorSpace = ColorSpace::Auto;  // Auto: sRGB for integer formats, linear for float
  bool isData = false;  // normal maps and label maps: never colour-encoded
  bool stamp = false;   // record the date and host in the file (off: identical bytes on every run)
};

// Writes through an AtomicFile (graph_runtime/AtomicFile.h): readers see the
// old file or the whole new one, links stay links, mode and owner are kept, an
// existing file of another kind is refused. The format is chosen by the
// extension. Throws std::runtime_error naming the file.
void writeImageFile(const std::filesystem::path& path, const cv::Mat& image, const ImageWriteOptions& options);
// The bytes writeImageFile would write for a file called `name` (its
// extension picks the format), in memory: for images embedded in other files
// (glTF binaries). Throws std::runtime_error naming `name`.
std::vector<unsigned char> encodeImage(const std::string& name, const cv::Mat& image, const ImageWriteOptions& options);
BitDepth resolveBitDepth(const std::filesystem::path& path, BitDepth requested, bool isData);

void srgbToLinearInPlace(cv::Mat& image);  // float32; alpha (4th channel) untouched
void linearToSrgbInPlace(cv::Mat& image);

}  // namespace skg
