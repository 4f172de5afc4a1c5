#include "SaveImageNode.h"

#include <opencv2/imgproc.hpp>

#include "graph_runtime/ComputeContext.h"
#include "graph_runtime/values/ImageValue.h"
#include "graph_runtime/values/LabelMapValue.h"
#include "graph_runtime/values/NormalMapValue.h"
#include "nodes/common/Parallel.h"
#include "io/ImageParams.h"

namespace skg {
namespace {

cv::Mat withMaskAlpha(const cv::Mat& rgb, const cv::Mat& mask) {
  cv::Mat alpha;
  if (mask.empty()) alpha = cv::Mat(rgb.size(), CV_32F, cv::Scalar(1.0f));
  else mask.convertTo(alpha, CV_32F, 1.0 / 255.0);
  cv::Mat out;
  cv::merge(std::vector<cv::Mat>{rgb, alpha}, out);
  return out;
}

// Integer files store label + 1 (0 = no region) as the integer value itself;
// float files store the label as a float (-1 = none).
cv::Mat labelsForFile(const cv::Mat& labels, BitDepth depth) {
  cv::Mat out;
  if (depth == BitDepth::U8 || depth == BitDepth::U16) {
    const double maxValue = depth == BitDepth::U8 ? 255.0 : 65535.0;
    labels.convertTo(out, CV_32F, 1.0 / maxValue, 1.0 / maxValue);
  } else {
    labels.convertTo(out, CV_32F);
  }
  return out;
}

}  // namespace

NodeTypeInfo makeSaveImageNode() {
  NodeTypeInfo t;
  t.name = "SaveImage";
  t.category = "Output";
  t.doc = "Writes an image, normal map or label map to a file (PNG, TIFF, JPEG, EXR).";
  t.sink = true;
  t.inputs = {{"image", {ValueType::Image, ValueType::NormalMap, ValueType::LabelMap}, true, false, "what to write"}};
  t.params = {
      ParamSpec::file("path", "out.png", FileRole::Write,
                      "file to write; the extension picks the format; relative to --output-dir when one is given", kImageFileFilter),
      ParamSpec::choice("bit_depth", "auto", bitDepthOptions(),
                        "auto: 16-bit PNG/TIFF, 8-bit JPEG, half EXR for images and float EXR for normal maps"),
      ParamSpec::choice("color_space", "auto", colorSpaceOptions(),
                        "images only: auto writes sRGB to integer files and linear to float files"),
      ParamSpec::choice("normal_convention", "opengl", normalConventionOptions(), "normal maps: +Y up (opengl) or -Y (directx)"),
      ParamSpec::choice("normal_encoding", "auto", {"auto", "encoded", "raw"},
                        "normal maps: (n+1)/2 in the file's range (encoded) or raw xyz floats (EXR/TIFF float); auto picks by format"),
      ParamSpec::boolean("write_mask", false, "normal maps: add the mask as an alpha channel"),
  };
  t.kernel = std::make_shared<FunctionKernel>([](ComputeContext& ctx) {
    const ParamSet& p = ctx.params();
    const auto path = ctx.resolveOutputPath(p.getString("path"));
    ImageWriteOptions opts;
    opts.bitDepth = bitDepthFromOption(p.getString("bit_depth"));
    opts.colorSpace = colorSpaceFromOption(p.getString("color_space"));
    opts.stamp = ctx.stampOutputs();
    const ValuePtr value = ctx.inputValue("image");
    cv::Mat pixels;
    if (auto img = std::dynamic_pointer_cast<const ImageValue>(value)) {
      pixels = img->image();
    } else if (auto nm = std::dynamic_pointer_cast<const NormalMapValue>(value)) {
      opts.isData = true;
      const BitDepth depth = resolveBitDepth(path, opts.bitDepth, true);
      const bool floatFile = depth == BitDepth::Half || depth == BitDepth::Float;
      const std::string enc = p.getString("normal_encoding");
      const bool raw = enc == "raw" || (enc == "auto" && floatFile);
      if (raw && !floatFile)
        throw std::runtime_error(path.string() + ": raw normals need a float file (EXR, or TIFF with bit_depth half/float)");
      const NormalConvention conv = normalConventionFromOption(p.getString("normal_convention"));
      if (raw) {
        pixels = nm->normals();  // written as is (the writer copies only what it re-encodes)
        if (conv == NormalConvention::DirectX) {
          pixels = pixels.clone();
          forEachPixel<cv::Vec3f>(pixels, [](cv::Vec3f& n) { n[1] = -n[1]; });
        }
      } else {
        pixels = encodeNormals(nm->normals(), conv);
      }
      if (p.getBool("write_mask")) pixels = withMaskAlpha(pixels, nm->mask());
    } else if (auto labels = std::dynamic_pointer_cast<const LabelMapValue>(value)) {
      opts.isData = true;
      pixels = labelsForFile(labels->labels(), resolveBitDepth(path, opts.bitDepth, true));
    } else {
      throw std::logic_error("SaveImage received an unsupported value");
    }
    writeImageFile(path, pixels, opts);
    ctx.recordFileWritten(path);
  });
  return t;
}

}  // namespace skg
