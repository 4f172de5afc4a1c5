#include "ImageValue.h"

#include <stdexcept>

#include "../BinaryIO.h"

namespace skg {

ImageValue::ImageValue(cv::Mat image) : image_(std::move(image)) {
  if (image_.empty() || image_.depth() != CV_32F || image_.channels() < 1 || image_.channels() > 4)
    throw std::invalid_argument("Image values must be non-empty float32 images with 1-4 channels");
}

std::size_t ImageValue::bytes() const { return image_.total() * image_.elemSize(); }

void ImageValue::write(BinaryWriter& out) const { out.mat(image_); }

ValuePtr ImageValue::read(BinaryReader& in) { return std::make_shared<ImageValue>(in.mat()); }

}  // namespace skg
