// The image codec module (ImageCodec.h): OpenImageIO behind the interface.
// Built as skingraph_image_codec.so and loaded at the first image read or
// write; it links OpenImageIO and OpenEXR, and nothing of SkinGraph's.
#include <OpenEXR/IlmThreadPool.h>
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <stdexcept>

#include "ImageCodec.h"

namespace skg {
namespace {

OIIO::TypeDesc typeOf(CodecDepth d) {
  switch (d) {
    case CodecDepth::U8: return OIIO::TypeDesc::UINT8;
    case CodecDepth::U16: return OIIO::TypeDesc::UINT16;
    case CodecDepth::Half: return OIIO::TypeDesc::HALF;
    case CodecDepth::Float: return OIIO::TypeDesc::FLOAT;
  }
  return OIIO::TypeDesc::FLOAT;
}

OIIO::ImageSpec specOf(const ImageEncoding& e) {
  OIIO::ImageSpec spec(e.width, e.height, e.channels, typeOf(e.depth));
  for (const auto& [key, value] : e.attributes) spec.attribute(key, value);
  return spec;
}

void emit(OIIO::ImageOutput& out, const std::string& target, const OIIO::ImageSpec& spec, const float* pixels, const std::string& name) {
  if (!out.open(target, spec)) {
    const std::string err = out.geterror();
    throw std::runtime_error(name + ": cannot open for writing (" + err + ")");
  }
  if (!out.write_image(OIIO::TypeDesc::FLOAT, pixels) || !out.close()) {
    const std::string err = out.geterror();
    throw std::runtime_error(name + ": writing failed (" + err + ")");
  }
}

std::string lowerExtension(const std::string& name) {
  std::string ext = std::filesystem::path(name).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

class OiioReader final : public ImageReader {
public:
  OiioReader(std::string name, std::unique_ptr<OIIO::ImageInput> in) : name_(std::move(name)), in_(std::move(in)) {
    const OIIO::ImageSpec& spec = in_->spec();
    header_.width = spec.width;
    header_.height = spec.height;
    header_.channels = spec.nchannels;
    header_.fileBits = static_cast<int>(spec.format.size() * 8);
    header_.fileIsFloat = spec.format.is_floating_point();
    header_.formatName = in_->format_name();
  }
  const ImageHeader& header() const override { return header_; }
  void readFloat(int channels, float* pixels) override {
    // OpenImageIO's JPEG and TIFF readers return success for a truncated file
    // (the missing rows come back as zeros) and only set the error state, so
    // both are checked: a damaged input is refused, never cooked with holes.
    const bool read = in_->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, pixels);
    if (!read || in_->has_error()) {
      std::string err = in_->geterror();
      if (const auto nl = err.find('\n'); nl != std::string::npos) err = err.substr(0, nl) + " ...";
      if (err.size() > 400) err = err.substr(0, 400) + " ...";
      throw std::runtime_error(name_ + ": the file is truncated or damaged; not every pixel could be decoded (" + err + ")");
    }
    in_->close();
  }

private:
  std::string name_;
  std::unique_ptr<OIIO::ImageInput> in_;
  ImageHeader header_;
};

class OiioCodec final : public ImageCodec {
public:
  std::unique_ptr<ImageReader> open(const std::string& path) const override {
    // Pixels as stored: PNG (and TIFF's unassociated extra samples) hold
    // straight alpha, which is what SkinGraph keeps in memory; without this
    // OpenImageIO would multiply colour by alpha on the way in.
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(path, &config);
    if (!in) throw std::runtime_error(path + ": cannot read the image (" + OIIO::geterror() + ")");
    return std::make_unique<OiioReader>(path, std::move(in));
  }
  bool canWrite(const std::string& name) const override { return OIIO::ImageOutput::create(name) != nullptr; }
  void write(const std::string& name, const std::string& target, const ImageEncoding& encoding, const float* pixels) const override {
    auto out = OIIO::ImageOutput::create(name);
    if (!out) throw std::runtime_error(name + ": no image writer for this extension");
    emit(*out, target, specOf(encoding), pixels, name);
  }
  std::vector<unsigned char> encode(const std::string& name, const ImageEncoding& encoding, const float* pixels) const override {
    std::vector<unsigned char> bytes;
    OIIO::Filesystem::IOVecOutput memory(bytes);
    auto out = OIIO::ImageOutput::create(name, &memory);
    if (!out || !out->supports("ioproxy"))
      throw std::runtime_error(name + ": no in-memory image writer has the extension '" + lowerExtension(name) + "'");
    emit(*out, name, specOf(encoding), pixels, name);
    return bytes;
  }
  void releaseThreads() const override {
    // Zero threads joins the pool's workers; a later EXR read or write starts
    // them again (OpenImageIO sets the count on each file it opens).
    IlmThread::ThreadPool::globalThreadPool().setNumThreads(0);
  }
};

}  // namespace
}  // namespace skg

extern "C" const skg::ImageCodec* skingraph_image_codec() {
  static const skg::OiioCodec codec;
  return &codec;
}
