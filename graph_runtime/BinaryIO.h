#pragma once
// Little binary streams for the on-disk cache. Readers check every length
// against what is left, so a truncated or corrupt entry throws instead of
// reading garbage.

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <opencv2/core.hpp>

namespace skg {

class BinaryWriter {
public:
  // Streams what is written to `sink` instead of keeping it: small writes are
  // gathered into chunks, large ones (image rows) passed straight through, so
  // a cache entry of a 4096x2048 map is never copied whole. Call flush() at the end.
  using Sink = std::function<void(const unsigned char* data, std::size_t size)>;
  BinaryWriter() = default;
  explicit BinaryWriter(Sink sink) : sink_(std::move(sink)) {}
  void flush();

  void bytes(const void* data, std::size_t size);
  void u32(std::uint32_t v) { bytes(&v, sizeof v); }
  void u64(std::uint64_t v) { bytes(&v, sizeof v); }
  void f64(double v) { bytes(&v, sizeof v); }
  void str(const std::string& s);
  void mat(const cv::Mat& m);  // empty allowed
  template <class T>
  void pod(const std::vector<T>& v) {
    u64(v.size());
    bytes(v.data(), v.size() * sizeof(T));
  }
  const std::vector<unsigned char>& buffer() const { return buffer_; }  // empty when streaming

private:
  Sink sink_;
  std::vector<unsigned char> buffer_;
};

class BinaryReader {
public:
  BinaryReader(const unsigned char* data, std::size_t size) : data_(data), size_(size) {}
  void bytes(void* out, std::size_t size);
  std::uint32_t u32() { std::uint32_t v; bytes(&v, sizeof v); return v; }
  std::uint64_t u64() { std::uint64_t v; bytes(&v, sizeof v); return v; }
  double f64() { double v; bytes(&v, sizeof v); return v; }
  std::string str();
  cv::Mat mat();
  template <class T>
  std::vector<T> pod() {
    const std::uint64_t n = u64();
    if (n > remaining() / sizeof(T)) throw std::runtime_error("corrupt data: array longer than the entry");
    std::vector<T> v(n);
    bytes(v.data(), n * sizeof(T));
    return v;
  }
  std::size_t remaining() const { return size_ - pos_; }

private:
  const unsigned char* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

}  // namespace skg
