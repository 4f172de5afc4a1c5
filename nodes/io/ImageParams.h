#pragma once
// Parameter choices shared by the image I/O nodes, and their conversions.

#include <string>
#include <vector>

#include "ImageFile.h"
#include "NormalEncoding.h"

namespace skg {

const std::vector<std::string>& colorSpaceOptions();  // auto, srgb, linear
ColorSpace colorSpaceFromOption(const std::string& option);
const std::vector<std::string>& bitDepthOptions();    // auto, 8, 16, half, float
BitDepth bitDepthFromOption(const std::string& option);
const std::vector<std::string>& normalConventionOptions();  // opengl, directx
NormalConvention normalConventionFromOption(const std::string& option);

inline constexpr const char* kImageFileFilter = "Images (*.png *.exr *.tif *.tiff *.jpg *.jpeg *.hdr)";

}  // namespace skg
