#include "BinaryIO.h"

#include <cstring>

namespace skg {

namespace {
constexpr std::size_t kStreamChunk = 256 * 1024;
}

void BinaryWriter::bytes(const void* data, std::size_t size) {
  const auto* p = static_cast<const unsigned char*>(data);
  if (sink_ && buffer_.size() + size > kStreamChunk) {
    flush();
    if (size >= kStreamChunk) {
      sink_(p, size);
      return;
    }
  }
  buffer_.insert(buffer_.end(), p, p + size);
}

void BinaryWriter::flush() {
  if (!sink_ || buffer_.empty()) return;
  sink_(buffer_.data(), buffer_.size());
  buffer_.clear();
}

void BinaryWriter::str(const std::string& s) {
  u64(s.size());
  bytes(s.data(), s.size());
}

void BinaryWriter::mat(const cv::Mat& m) {
  u32(static_cast<std::uint32_t>(m.rows));
  u32(static_cast<std::uint32_t>(m.cols));
  u32(static_cast<std::uint32_t>(m.type()));
  if (m.empty()) return;
  const std::size_t rowBytes = m.cols * m.elemSize();
  if (m.isContinuous()) bytes(m.data, rowBytes * m.rows);
  else for (int y = 0; y < m.rows; ++y) bytes(m.ptr(y), rowBytes);
}

void BinaryReader::bytes(void* out, std::size_t size) {
  if (size > remaining()) throw std::runtime_error("corrupt data: entry ends early");
  std::memcpy(out, data_ + pos_, size);
  pos_ += size;
}

std::string BinaryReader::str() {
  const std::uint64_t n = u64();
  if (n > remaining()) throw std::runtime_error("corrupt data: string longer than the entry");
  std::string s(n, '\0');
  bytes(s.data(), n);
  return s;
}

cv::Mat BinaryReader::mat() {
  const int rows = static_cast<int>(u32());
  const int cols = static_cast<int>(u32());
  const int type = static_cast<int>(u32());
  if (rows < 0 || cols < 0 || CV_MAT_DEPTH(type) > CV_16F) throw std::runtime_error("corrupt data: bad matrix header");
  if (rows == 0 || cols == 0) return cv::Mat();
  const std::size_t elem = CV_ELEM_SIZE(type);
  if (std::size_t(rows) * cols > remaining() / elem) throw std::runtime_error("corrupt data: matrix larger than the entry");
  cv::Mat m(rows, cols, type);
  bytes(m.data, std::size_t(rows) * cols * elem);
  return m;
}

}  // namespace skg
