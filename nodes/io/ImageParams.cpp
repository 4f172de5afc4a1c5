#include "ImageParams.h"

#include <stdexcept>

namespace skg {

const std::vector<std::string>& colorSpaceOptions() {
  static const std::vector<std::string> o{"auto", "srgb", "linear"};
  return o;
}

ColorSpace colorSpaceFromOption(const std::string& option) {
  if (option == "srgb") return ColorSpace::SRGB;
  if (option == "linear") return ColorSpace::Linear;
  return ColorSpace::Auto;
}

const std::vector<std::string>& bitDepthOptions() {
  static const std::vector<std::string> o{"auto", "8", "16", "half", "float"};
  return o;
}

BitDepth bitDepthFromOption(const std::string& option) {
  if (option == "8") return BitDepth::U8;
  if (option == "16") return BitDepth::U16;
  if (option == "half") return BitDepth::Half;
  if (option == "float") return BitDepth::Float;
  return BitDepth::Auto;
}

const std::vector<std::string>& normalConventionOptions() {
  static const std::vector<std::string> o{"opengl", "directx"};
  return o;
}

NormalConvention normalConventionFromOption(const std::string& option) {
  return option == "directx" ? NormalConvention::DirectX : NormalConvention::OpenGL;
}

}  // namespace skg
