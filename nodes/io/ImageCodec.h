#pragma once
// The file-format half of image I/O: OpenImageIO, in a module of its own
// (skingraph_image_codec.so) that is loaded the first time an image is read
// or written.
//
// Why a module: Debian's OpenImageIO brings 264 shared libraries (FFmpeg,
// GDAL, DCMTK...), all bound at load time. Linked into skingraph-cook, they
// cost every process about half a second before main() (measured with a
// program that only links OpenImageIO), which dwarfs an up-to-date re-cook
// (2 ms of work), `--version`, `--list-presets`, and each farm job that only
// moves cache entries. Loaded on demand, only a process that touches an
// image file pays it.
//
// The interface is C++ (the module is built with the program, against the
// same libstdc++ and OpenCV); everything SkinGraph decides about images
// (checks, limits, colour encoding, messages' wording) stays in ImageFile.cpp,
// and the module only moves pixels between files and float buffers. Errors
// are std::runtime_error whose message starts with the file's name.

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace skg {

struct ImageHeader {
  int width = 0, height = 0, channels = 0;
  int fileBits = 0;
  bool fileIsFloat = false;
  std::string formatName;
};

class ImageReader {
public:
  virtual ~ImageReader() = default;
  virtual const ImageHeader& header() const = 0;
  // The first `channels` channels as float32, rows top to bottom, into
  // `pixels` (width * height * channels floats). A truncated or damaged file
  // throws, even where the format's reader reports success.
  virtual void readFloat(int channels, float* pixels) = 0;
};

enum class CodecDepth { U8, U16, Half, Float };

struct ImageEncoding {
  int width = 0, height = 0, channels = 0;
  CodecDepth depth = CodecDepth::U16;
  std::vector<std::pair<std::string, std::string>> attributes;  // "compression", "oiio:ColorSpace", "Software"...
};

class ImageCodec {
public:
  virtual ~ImageCodec() = default;
  virtual std::unique_ptr<ImageReader> open(const std::string& path) const = 0;
  // Whether a writer exists for the name's extension.
  virtual bool canWrite(const std::string& name) const = 0;
  // Writes float pixels to `target` in the format `name`'s extension names.
  virtual void write(const std::string& name, const std::string& target, const ImageEncoding& encoding, const float* pixels) const = 0;
  // The same, into memory (formats that can write to memory).
  virtual std::vector<unsigned char> encode(const std::string& name, const ImageEncoding& encoding, const float* pixels) const = 0;
  // Joins OpenEXR's worker threads (ProcessResources.h).
  virtual void releaseThreads() const = 0;
};

// The codec, loaded on first use (thread-safe). Throws std::runtime_error
// naming the module when it cannot be loaded.
const ImageCodec& imageCodec();
// Whether the module is loaded (nothing to release otherwise).
bool imageCodecLoaded();

}  // namespace skg

// The module's one entry point.
extern "C" const skg::ImageCodec* skingraph_image_codec();
