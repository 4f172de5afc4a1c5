// libFuzzer: a photo set's light files, through loadPhotoSet (what the
// PhotoSet node calls). The first byte picks the layout:
//   even: the bytes are lights.json, beside eight valid 8x8 photos p0.png ... p7.png;
//   odd:  DiLiGenT's filenames.txt, light_directions.txt and
//         light_intensities.txt, the bytes split at the first two NULs.
// The only acceptable failure is std::runtime_error (a message naming the
// file): any other exception, a crash or a sanitizer report is a bug.
#include <cstring>
#include <stdexcept>

#include "FuzzFiles.h"
#include "capture/PhotoSetLoader.h"
#include "io/ImageFile.h"

namespace fs = std::filesystem;

namespace {

const fs::path& photoFolder() {
  static const fs::path dir = [] {
    const fs::path d = skg::fuzz::scratchFolder() / "photos";
    fs::create_directories(d);
    for (int i = 0; i < 8; ++i)
      skg::writeImageFile(d / ("p" + std::to_string(i) + ".png"), cv::Mat(8, 8, CV_32FC3, cv::Scalar(0.1 * i, 0.5, 0.7)), {});
    return d;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const fs::path& dir = photoFolder();
  for (const char* f : {"lights.json", "filenames.txt", "light_directions.txt", "light_intensities.txt"}) fs::remove(dir / f);
  const std::uint8_t* body = data + 1;
  const std::size_t n = size - 1;
  if (data[0] % 2 == 0) {
    skg::fuzz::writeBytes(dir / "lights.json", body, n);
  } else {
    const auto* a = static_cast<const std::uint8_t*>(std::memchr(body, 0, n));
    const std::uint8_t* end = body + n;
    const auto* b = a ? static_cast<const std::uint8_t*>(std::memchr(a + 1, 0, std::size_t(end - a - 1))) : nullptr;
    skg::fuzz::writeBytes(dir / "filenames.txt", body, std::size_t((a ? a : end) - body));
    if (a) skg::fuzz::writeBytes(dir / "light_directions.txt", a + 1, std::size_t((b ? b : end) - a - 1));
    if (b) skg::fuzz::writeBytes(dir / "light_intensities.txt", b + 1, std::size_t(end - b - 1));
  }
  try {
    (void)skg::loadPhotoSet(dir, {});
  } catch (const std::runtime_error&) {
  }
  return 0;
}
