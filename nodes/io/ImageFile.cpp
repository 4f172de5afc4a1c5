#include "ImageFile.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <ctime>
#include <stdexcept>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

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
void addProvenance(OIIO::ImageSpec& spec, bool stamp) {
  spec.attribute("Software", "SkinGraph");
  if (!stamp) {
    spec.attribute("DateTime", "");
    return;
  }
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  char date[32];
  std::strftime(date, sizeof date, "%Y:%m:%d %H:%M:%S", &local);
  spec.attribute("DateTime", date);
  if (const std::string host = hostName(); !host.empty()) spec.attribute("HostComputer", host);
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
  auto in = OIIO::ImageInput::open(name);
  if (!in) throw std::runtime_error(name + ": cannot read the image (" + OIIO::geterror() + ")");
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0) throw std::runtime_error(name + ": the image is empty");
  if (spec.nchannels <= 0) throw std::runtime_error(name + ": the image declares no channels");
  const int channels = std::min(spec.nchannels, 4);
  // A few hundred bytes of header can declare gigapixels: refuse before allocating.
  const double bytes = double(spec.width) * double(spec.height) * channels * sizeof(float);
  const double limit = maxBytes > 0 ? maxBytes : defaultMaxBytes();
  if (bytes > limit || spec.width > kMaxImageSide || spec.height > kMaxImageSide)
    throw std::runtime_error(name + ": declares " + sizeText(spec.width, spec.height) + " pixels x " + std::to_string(channels) +
                             " channels (" + formatBytes(bytes) + " as float), over the limit of " + formatBytes(limit) + " and " +
                             std::to_string(kMaxImageSide) + " pixels a side (--max-memory-gb); not read");
  cv::Mat image(spec.height, spec.width, CV_32FC(channels));
  // OpenImageIO's JPEG and TIFF readers return success for a truncated file
  // (the missing rows come back as zeros) and only set the error state, so
  // both are checked: a damaged input is refused, never cooked with holes.
  const bool read = in->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, image.data);
  if (!read || in->has_error()) {
    std::string err = in->geterror();
    if (const auto nl = err.find('\n'); nl != std::string::npos) err = err.substr(0, nl) + " ...";
    if (err.size() > 400) err = err.substr(0, 400) + " ...";
    throw std::runtime_error(name + ": the file is truncated or damaged; not every pixel could be decoded (" + err + ")");
  }
  const bool fileFloat = spec.format.is_floating_point();
  if (info) {
    info->fileBits = static_cast<int>(spec.format.size() * 8);
    info->fileIsFloat = fileFloat;
    info->formatName = in->format_name();
  }
  in->close();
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
  OIIO::ImageSpec spec;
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
  const OIIO::TypeDesc type = depth == BitDepth::U8    ? OIIO::TypeDesc::UINT8
                              : depth == BitDepth::U16 ? OIIO::TypeDesc::UINT16
                              : depth == BitDepth::Half ? OIIO::TypeDesc::HALF
                                                        : OIIO::TypeDesc::FLOAT;
  p.spec = OIIO::ImageSpec(p.pixels.cols, p.pixels.rows, p.pixels.channels(), type);
  if (isFloatFormat(ext)) p.spec.attribute("compression", "zip");
  p.spec.attribute("oiio:ColorSpace", srgb ? "sRGB" : "Linear");
  addProvenance(p.spec, options.stamp);
  return p;
}

void emitImage(OIIO::ImageOutput& out, const std::string& target, const PreparedImage& p, const std::string& name) {
  if (!out.open(target, p.spec)) {
    const std::string err = out.geterror();
    throw std::runtime_error(name + ": cannot open for writing (" + err + ")");
  }
  if (!out.write_image(OIIO::TypeDesc::FLOAT, p.pixels.data) || !out.close()) {
    const std::string err = out.geterror();
    throw std::runtime_error(name + ": writing failed (" + err + ")");
  }
}

}  // namespace

void writeImageFile(const std::filesystem::path& path, const cv::Mat& image, const ImageWriteOptions& options) {
  const std::string name = path.string();
  const PreparedImage prepared = prepareImage(name, path, image, options);
  // The writer is chosen by the extension before anything on disk is touched;
  // the temporary keeps that extension.
  auto out = OIIO::ImageOutput::create(name);
  if (!out) throw std::runtime_error(name + ": no image format has the extension '" + lowerExtension(path) + "' (use .png, .exr, .tif or .jpg)");
  AtomicFile file(path);  // the extension decides the kind a replaced file must be
  emitImage(*out, file.temporaryPath().string(), prepared, name);
  file.commit();
}

std::vector<unsigned char> encodeImage(const std::string& name, const cv::Mat& image, const ImageWriteOptions& options) {
  const PreparedImage prepared = prepareImage(name, name, image, options);
  std::vector<unsigned char> bytes;
  OIIO::Filesystem::IOVecOutput memory(bytes);
  auto out = OIIO::ImageOutput::create(name, &memory);
  if (!out || !out->supports("ioproxy"))
    throw std::runtime_error(name + ": no in-memory image writer has the extension '" + lowerExtension(name) + "'");
  emitImage(*out, name, prepared, name);
  return bytes;
}

}  // namespace skg
