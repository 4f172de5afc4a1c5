// libFuzzer: bytes as an image file, through readImageFile (what LoadImage,
// LoadNormalMap and PhotoSet call): OpenImageIO's readers, then SkinGraph's
// checks (declared size against the memory limit, truncation, non-finite
// pixels). The first byte picks the extension. The only acceptable failure
// is std::runtime_error naming the file.
#include <stdexcept>

#include "FuzzFiles.h"
#include "io/ImageFile.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* const kExtensions[] = {".png", ".exr", ".tif", ".jpg", ".hdr", ".pfm"};
  const auto path = skg::fuzz::scratchFolder() / (std::string("image") + kExtensions[data[0] % 6]);
  skg::fuzz::writeBytes(path, data + 1, size - 1);
  try {
    // 64 MiB: a fuzzer's input must not make a 20 GiB allocation legal.
    (void)skg::readImageFile(path, skg::ColorSpace::Auto, nullptr, 64.0 * (1 << 20));
  } catch (const std::runtime_error&) {
  }
  return 0;
}
