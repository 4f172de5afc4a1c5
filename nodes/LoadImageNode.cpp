#include "LoadImageNode.h"

#include <opencv2/imgproc.hpp>

#include "graph_runtime/ComputeContext.h"
#include "graph_runtime/values/ImageValue.h"
#include "io/ImageParams.h"

namespace skg {
namespace {

// Converts between channel layouts; gray uses Rec. 709 luminance on linear values.
cv::Mat convertChannels(const cv::Mat& image, const std::string& layout) {
  const int ch = image.channels();
  const int want = layout == "gray" ? 1 : layout == "rgb" ? 3 : layout == "rgba" ? 4 : ch;
  if (want == ch) return image;
  cv::Mat rgb;
  if (ch == 1 || ch == 2) {
    cv::Mat planes[4];
    cv::split(image, planes);
    cv::merge(std::vector<cv::Mat>{planes[0], planes[0], planes[0]}, rgb);
  } else {
    cv::Mat planes[4];
    cv::split(image, planes);
    cv::merge(std::vector<cv::Mat>{planes[0], planes[1], planes[2]}, rgb);
  }
  if (want == 3) return rgb;
  if (want == 4) {
    cv::Mat alpha = ch == 4 || ch == 2 ? cv::Mat() : cv::Mat(image.size(), CV_32F, cv::Scalar(1.0f));
    if (alpha.empty()) cv::extractChannel(image, alpha, ch - 1);
    cv::Mat out;
    cv::merge(std::vector<cv::Mat>{rgb, alpha}, out);
    return out;
  }
  cv::Mat gray;
  cv::transform(rgb, gray, cv::Matx13f(0.2126f, 0.7152f, 0.0722f));
  return gray;
}

}  // namespace

NodeTypeInfo makeLoadImageNode() {
  NodeTypeInfo t;
  t.name = "LoadImage";
  t.category = "Input";
  t.doc = "Reads an image file (PNG, TIFF, JPEG, EXR...) as a float32 linear image.";
  t.outputs = {{"image", ValueType::Image, "the image, float32 linear"}};
  t.params = {
      ParamSpec::file("path", "", FileRole::Read, "image file; relative paths resolve against the graph's folder", kImageFileFilter),
      ParamSpec::choice("color_space", "auto", colorSpaceOptions(),
                        "how the file's values are encoded: auto takes integer files as sRGB and float files as linear"),
      ParamSpec::choice("channels", "keep", {"keep", "gray", "rgb", "rgba"}, "channel layout of the output"),
  };
  t.kernel = std::make_shared<FunctionKernel>([](ComputeContext& ctx) {
    const auto path = ctx.resolveInputPath(ctx.params().getString("path"));
    cv::Mat image = readImageFile(path, colorSpaceFromOption(ctx.params().getString("color_space")), nullptr, ctx.limits().maxBytes);
    ctx.setOutput("image", std::make_shared<ImageValue>(convertChannels(image, ctx.params().getString("channels"))));
  });
  return t;
}

}  // namespace skg
