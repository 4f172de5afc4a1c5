#include "ImageFile.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <ctime>
#include <stdexcept>

#include "ImageCodec.h"
#include "ExrEncoder.h"
#include "PngEncoder.h"
#include "graph_runtime/AtomicFile.h"
#include "graph_runtime/CostLimits.h"
#include "nodes/common/Parallel.h"

namespace skg {
namespace {

// OpenCV's matrices index rows and columns with int; 2^16 a side is also four
// times the largest map any node makes.
constexpr int kMaxImageSide = 65536;

bool isFloatFormat(const std::string& ext) { return ext == ".exr" || ext == ".hdr" || ext == ".pfm"; }

// The sRGB transfer function (IEC 61966-2-1), per channel.
float srgbToLinear(float s) { return s <= 0.04045f ? s / 12.92f : std::pow((s + 0.055f) / 1.055f, 2.4f); }
float linearToSrgb(float l) { return l <= 0.0031308f ? l * 12.92f : 1.055f * std::pow(l, 1.0f / 2.4f) - 0.055f; }

template <class F>
void applyToColour(cv::Mat& image, F f) {
  CV_Assert(image.depth() == CV_32F);
  const int ch = image.channels();
  const int colour = ch == 4 ? 3 : ch == 2 ? 1 : ch;
  skg::parallelFor(cv::Range(0, image.rows), [&](const cv::Range& r) {
    for (int y = r.start; y < r.end; ++y) {
      float* p = image.ptr<float>(y);
      for (int x = 0; x < image.cols; ++x)
        for (int c = 0; c < colour; ++c) p[x * ch + c] = f(p[x * ch + c]);
    }
  });
}

// Files carry no time or host unless asked (ImageWriteOptions::stamp), so the
// same graph and inputs give the same bytes on any machine and run.
// OpenImageIO's EXR and TIFF writers add the current time when the spec has no
// "DateTime"; an empty one makes them write none.
void addProvenance(ImageEncoding& encoding, bool stamp) {
  encoding.attributes.emplace_back("Software", "SkinGraph");
  if (!stamp) {
    encoding.attributes.emplace_back("DateTime", "");
    return;
  }
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  char date[32];
  std::strftime(date, sizeof date, "%Y:%m:%d %H:%M:%S", &local);
  encoding.attributes.emplace_back("DateTime", date);
  if (const std::string host = hostName(); !host.empty()) encoding.attributes.emplace_back("HostComputer", host);
}

}  // namespace

void srgbToLinearInPlace(cv::Mat& image) { applyToColour(image, srgbToLinear); }

void linearToSrgbInPlace(cv::Mat& image) {
  applyToColour(image, [](float v) { return linearToSrgb(std::clamp(v, 0.0f, 1.0f)); });
}

cv::Mat readImageFile(const std::filesystem::path& path, ColorSpace colorSpace, ImageReadInfo* info, double maxBytes) {
  const std::string name = path.string();
  // One status (links followed): what it reaches must be a regular file; a
  // device (/dev/zero, /dev/urandom), a FIFO or a socket would hang the reader.
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) throw std::runtime_error(name + ": no such file");
  if (std::filesystem::is_directory(status)) throw std::runtime_error(name + ": is a folder, not an image");
  if (!std::filesystem::is_regular_file(status))
    throw std::runtime_error(name + ": not a regular file (a device, FIFO or socket); images are read from files");
  const std::unique_ptr<ImageReader> in = imageCodec().open(name);
  const ImageHeader& spec = in->header();
  if (spec.width <= 0 || spec.height <= 0) throw std::runtime_error(name + ": the image is empty");
  if (spec.channels <= 0) throw std::runtime_error(name + ": the image declares no channels");
  const int channels = std::min(spec.channels, 4);
  // A few hundred bytes of header can declare gigapixels: refuse before allocating.
  const double bytes = double(spec.width) * double(spec.height) * channels * sizeof(float);
  const double limit = maxBytes > 0 ? maxBytes : defaultMaxBytes();
  if (bytes > limit || spec.width > kMaxImageSide || spec.height > kMaxImageSide)
    throw std::runtime_error(name + ": declares " + sizeText(spec.width, spec.height) + " pixels x " + std::to_string(channels) +
                             " channels (" + formatBytes(bytes) + " as float), over the limit of " + formatBytes(limit) + " and " +
                             std::to_string(kMaxImageSide) + " pixels a side (--max-memory-gb); not read");
  cv::Mat image(spec.height, spec.width, CV_32FC(channels));
  in->readFloat(channels, image.ptr<float>());
  const bool fileFloat = spec.fileIsFloat;
  if (info) {
    info->fileBits = spec.fileBits;
    info->fileIsFloat = fileFloat;
    info->formatName = spec.formatName;
  }
  if (fileFloat && !cv::checkRange(image)) throw std::runtime_error(name + ": the image holds NaN or infinite pixels");
  const bool srgb = colorSpace == ColorSpace::SRGB || (colorSpace == ColorSpace::Auto && !fileFloat);
  if (srgb) srgbToLinearInPlace(image);
  return image;
}

BitDepth resolveBitDepth(const std::filesystem::path& path, BitDepth requested, bool isData) {
  const std::string ext = lowerExtension(path);
  if (requested != BitDepth::Auto) return requested;
  if (ext == ".jpg" || ext == ".jpeg") return BitDepth::U8;
  if (isFloatFormat(ext)) return isData ? BitDepth::Float : BitDepth::Half;
  return BitDepth::U16;
}

namespace {

// The pixels (colour-encoded as asked) and the file's spec for one write;
// every check happens here, before anything is written anywhere.
struct PreparedImage {
  cv::Mat pixels;
  ImageEncoding encoding;
};

PreparedImage prepareImage(const std::string& name, const std::filesystem::path& path, const cv::Mat& image, const ImageWriteOptions& options) {
  if (image.empty() || image.depth() != CV_32F || image.channels() > 4)
    throw std::runtime_error(name + ": only float32 images of 1-4 channels can be written");
  const std::string ext = lowerExtension(path);
  const BitDepth depth = resolveBitDepth(path, options.bitDepth, options.isData);
  const bool floatFile = depth == BitDepth::Half || depth == BitDepth::Float;
  if ((ext == ".jpg" || ext == ".jpeg") && depth != BitDepth::U8)
    throw std::runtime_error(name + ": JPEG stores 8 bits per channel only; choose PNG, TIFF or EXR for more");
  if (ext == ".png" && floatFile) throw std::runtime_error(name + ": PNG stores 8 or 16-bit integers; use EXR or TIFF for float");
  if (isFloatFormat(ext) && !floatFile) throw std::runtime_error(name + ": EXR stores half or float; choose bit depth half or float");

  PreparedImage p;
  p.pixels = image.isContinuous() ? image : image.clone();
  const bool srgb = !options.isData &&
                    (options.colorSpace == ColorSpace::SRGB || (options.colorSpace == ColorSpace::Auto && !floatFile));
  if (srgb) {
    p.pixels = p.pixels.clone();
    linearToSrgbInPlace(p.pixels);
  }
  p.encoding.width = p.pixels.cols;
  p.encoding.height = p.pixels.rows;
  p.encoding.channels = p.pixels.channels();
  p.encoding.depth = depth == BitDepth::U8 ? CodecDepth::U8 : depth == BitDepth::U16 ? CodecDepth::U16 : depth == BitDepth::Half ? CodecDepth::Half
                                                                                                                                : CodecDepth::Float;
  if (isFloatFormat(ext)) p.encoding.attributes.emplace_back("compression", "zip");
  p.encoding.attributes.emplace_back("oiio:ColorSpace", srgb ? "sRGB" : "Linear");
  addProvenance(p.encoding, options.stamp);
  return p;
}


// PNG and EXR are written by SkinGraph's own parallel encoders
// (PngEncoder.h, ExrEncoder.h), with the colour chunks, text and attributes
// the codec wrote; other formats go to the codec module.
bool ownEncoder(const std::filesystem::path& path) {
  const std::string ext = lowerExtension(path);
  return ext == ".png" || ext == ".exr";
}

void encodeOwn(const std::filesystem::path& path, const PreparedImage& p, const ByteSink& sink) {
  if (lowerExtension(path) == ".exr") {
    std::vector<std::pair<std::string, std::string>> attributes;
    for (const auto& [key, value] : p.encoding.attributes) {
      if (key == "compression") continue;
      attributes.emplace_back(key == "DateTime" ? "capDate" : key, value);  // OpenEXR's name for the capture date
    }
    encodeExr(p.pixels, p.encoding.depth == CodecDepth::Half, attributes, sink);
    return;
  }
  PngMetadata meta;
  for (const auto& [key, value] : p.encoding.attributes) {
    if (key == "oiio:ColorSpace") meta.srgb = value == "sRGB";
    if (key != "compression") meta.text.emplace_back(key, value);
  }
  encodePng(p.pixels, p.encoding.depth == CodecDepth::U8 ? 8 : 16, meta, sink);
}

}  // namespace

void writeImageFile(const std::filesystem::path& path, const cv::Mat& image, const ImageWriteOptions& options) {
  const std::string name = path.string();
  const PreparedImage prepared = prepareImage(name, path, image, options);
  if (ownEncoder(path)) {
    // Straight to the temporary file, strip by strip or chunk by chunk.
    AtomicFile file(path);
    encodeOwn(path, prepared, [&](const unsigned char* b, std::size_t n) { file.write(std::string_view(reinterpret_cast<const char*>(b), n)); });
    file.commit();
    return;
  }
  // The writer is chosen by the extension before anything on disk is touched;
  // the temporary keeps that extension.
  const ImageCodec& codec = imageCodec();
  if (!codec.canWrite(name))
    throw std::runtime_error(name + ": no image format has the extension '" + lowerExtension(path) + "' (use .png, .exr, .tif or .jpg)");
  AtomicFile file(path);  // the extension decides the kind a replaced file must be
  codec.write(name, file.temporaryPath().string(), prepared.encoding, prepared.pixels.ptr<float>());
  file.commit();
}

std::vector<unsigned char> encodeImage(const std::string& name, const cv::Mat& image, const ImageWriteOptions& options) {
  const PreparedImage prepared = prepareImage(name, name, image, options);
  if (ownEncoder(name)) {
    std::vector<unsigned char> bytes;
    encodeOwn(name, prepared, [&](const unsigned char* b, std::size_t n) { bytes.insert(bytes.end(), b, b + n); });
    return bytes;
  }
  return imageCodec().encode(name, prepared.encoding, prepared.pixels.ptr<float>());
}

}  // namespace skg
