#include "PhotoSetValue.h"

#include <stdexcept>

#include "../BinaryIO.h"

namespace skg {

PhotoSetValue::PhotoSetValue(std::vector<cv::Mat> images, std::vector<PhotoLight> lights, cv::Mat mask)
    : images_(std::move(images)), lights_(std::move(lights)), mask_(std::move(mask)) {
  if (images_.empty()) throw std::invalid_argument("a PhotoSet needs at least one photograph");
  if (images_.size() != lights_.size()) throw std::invalid_argument("a PhotoSet needs one light per photograph");
  for (const cv::Mat& im : images_) {
    if (im.size() != images_.front().size() || im.type() != images_.front().type())
      throw std::invalid_argument("the photographs of a PhotoSet must share size and type");
    if (im.type() != CV_32FC1 && im.type() != CV_32FC3)
      throw std::invalid_argument("PhotoSet photographs must be float32 gray or RGB");
  }
  if (!mask_.empty() && (mask_.type() != CV_8UC1 || mask_.size() != images_.front().size()))
    throw std::invalid_argument("a PhotoSet's mask must be 8-bit, one channel, and the size of the photographs");
}

std::size_t PhotoSetValue::bytes() const {
  std::size_t n = mask_.total() * mask_.elemSize();
  for (const cv::Mat& im : images_) n += im.total() * im.elemSize();
  return n + lights_.size() * sizeof(PhotoLight);
}

void PhotoSetValue::write(BinaryWriter& out) const {
  out.u64(images_.size());
  for (std::size_t i = 0; i < images_.size(); ++i) {
    const PhotoLight& l = lights_[i];
    out.mat(images_[i]);
    out.bytes(&l.direction, sizeof l.direction);
    out.bytes(&l.intensity, sizeof l.intensity);
    out.u32(l.isPoint ? 1 : 0);
    out.bytes(&l.position, sizeof l.position);
    out.str(l.source);
  }
  out.mat(mask_);
}

ValuePtr PhotoSetValue::read(BinaryReader& in) {
  const std::uint64_t n = in.u64();
  if (n > 100000) throw std::runtime_error("corrupt data: implausible photograph count");
  std::vector<cv::Mat> images;
  std::vector<PhotoLight> lights;
  for (std::uint64_t i = 0; i < n; ++i) {
    images.push_back(in.mat());
    PhotoLight l;
    in.bytes(&l.direction, sizeof l.direction);
    in.bytes(&l.intensity, sizeof l.intensity);
    l.isPoint = in.u32() != 0;
    in.bytes(&l.position, sizeof l.position);
    l.source = in.str();
    lights.push_back(std::move(l));
  }
  cv::Mat mask = in.mat();
  return std::make_shared<PhotoSetValue>(std::move(images), std::move(lights), std::move(mask));
}

}  // namespace skg
