// SkinGraph's parallel PNG encoder against an independent decoder
// (OpenImageIO, through libpng): every pixel decodes to round(v * max) of
// what was written, for every channel count, both bit depths, sizes that
// leave a partial last strip, and content that exercises every filter.
#include <zlib.h>

#include <cstring>
#include <gtest/gtest.h>
#include <OpenImageIO/imageio.h>

#include "io/PngEncoder.h"
#include "support/TestPaths.h"

using namespace skg;

namespace {

// Smooth ramps (Sub/Up/Average/Paeth win), noise (None wins) and flat runs.
cv::Mat mixedContent(int w, int h, int channels, int seed) {
  cv::Mat m(h, w, CV_32FC(channels));
  cv::RNG rng(seed);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < channels; ++c) {
        float v;
        if (y % 3 == 0) v = float(x + c * 7) / float(w + 14);
        else if (y % 3 == 1) v = rng.uniform(0.f, 1.f);
        else v = x < w / 2 ? 0.25f : float(y) / float(h);
        m.ptr<float>(y)[x * channels + c] = v;
      }
  m.at<float>(0, 0) = -0.5f;  // clamped to 0
  m.ptr<float>(h - 1)[(w - 1) * channels] = 1.5f;  // clamped to the maximum
  return m;
}

std::vector<unsigned short> decode(const std::filesystem::path& file, int& w, int& h, int& ch, int& bits) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // as stored: PNG's alpha is straight
  auto in = OIIO::ImageInput::open(file.string(), &config);
  EXPECT_TRUE(in) << OIIO::geterror();
  if (!in) return {};
  const OIIO::ImageSpec& s = in->spec();
  w = s.width, h = s.height, ch = s.nchannels, bits = int(s.format.size() * 8);
  std::vector<unsigned short> px(std::size_t(w) * h * ch);
  EXPECT_TRUE(in->read_image(0, 0, 0, ch, OIIO::TypeDesc::UINT16, px.data())) << in->geterror();
  EXPECT_FALSE(in->has_error());
  return px;
}

}  // namespace

TEST(PngEncoder, EveryPixelDecodesToTheRoundedSampleAtBothDepthsAndAllChannelCounts) {
  test::TempDir dir;
  for (int bits : {8, 16})
    for (int channels = 1; channels <= 4; ++channels) {
      // 3000 x 61 at 16 bits RGBA is 24 kB a row: 43 rows a strip, so two
      // full strips and a partial one; odd sizes test the row and strip ends.
      const cv::Mat m = mixedContent(3001, 113, channels, bits + channels);
      const auto file = dir / ("p" + std::to_string(bits) + "_" + std::to_string(channels) + ".png");
      test::writeBytes(file, encodePng(m, bits, {}));
      int w = 0, h = 0, ch = 0, fileBits = 0;
      const std::vector<unsigned short> px = decode(file, w, h, ch, fileBits);
      ASSERT_EQ(w, m.cols);
      ASSERT_EQ(h, m.rows);
      ASSERT_EQ(ch, channels);
      EXPECT_EQ(fileBits, bits);
      const float maxCode = bits == 8 ? 255.f : 65535.f;
      std::size_t wrong = 0;
      for (int y = 0; y < h; ++y)
        for (int i = 0; i < w * ch; ++i) {
          const float v = std::clamp(m.ptr<float>(y)[i], 0.f, 1.f);
          // OpenImageIO widens 8-bit codes c to c * 257 when read as 16 bits.
          const long expect = std::lround(v * maxCode) * (bits == 8 ? 257 : 1);
          wrong += px[std::size_t(y) * w * ch + i] != expect;
        }
      EXPECT_EQ(wrong, 0u) << bits << "-bit, " << channels << " channels";
    }
}

TEST(PngEncoder, TheStreamIsOneValidZlibStreamWithTheColourChunksAndText) {
  // Walks the chunks: CRCs valid, IDATs form one zlib stream that inflates
  // to exactly height * (1 + row bytes) with a correct Adler-32 (inflate
  // checks it), sRGB or linear gAMA as asked, tEXt as given.
  const cv::Mat m = mixedContent(700, 300, 3, 3);
  PngMetadata meta;
  meta.srgb = true;
  meta.text = {{"Software", "SkinGraph"}};
  const std::vector<unsigned char> png = encodePng(m, 16, meta);
  ASSERT_GT(png.size(), 8u);
  std::size_t at = 8;
  std::vector<unsigned char> zdata;
  std::vector<std::string> types;
  std::string text;
  while (at + 12 <= png.size()) {
    const std::uint32_t n = (std::uint32_t(png[at]) << 24) | (png[at + 1] << 16) | (png[at + 2] << 8) | png[at + 3];
    const std::string type(reinterpret_cast<const char*>(&png[at + 4]), 4);
    ASSERT_LE(at + 12 + n, png.size());
    const std::uint32_t crc = (std::uint32_t(png[at + 8 + n]) << 24) | (png[at + 9 + n] << 16) | (png[at + 10 + n] << 8) | png[at + 11 + n];
    EXPECT_EQ(crc, crc32(0, &png[at + 4], n + 4)) << type;
    if (type == "IDAT") zdata.insert(zdata.end(), &png[at + 8], &png[at + 8] + n);
    if (type == "tEXt") text.assign(reinterpret_cast<const char*>(&png[at + 8]), n);
    if (types.empty() || types.back() != type) types.push_back(type);
    at += 12 + n;
  }
  EXPECT_EQ(at, png.size());
  EXPECT_EQ(types, (std::vector<std::string>{"IHDR", "gAMA", "sRGB", "cHRM", "tEXt", "IDAT", "IEND"}));
  EXPECT_EQ(text, std::string("Software\0SkinGraph", 18));
  const std::size_t expected = std::size_t(300) * (1 + 700 * 6);
  std::vector<unsigned char> raw(expected + 1);
  uLongf rawSize = static_cast<uLongf>(raw.size());
  ASSERT_EQ(uncompress(raw.data(), &rawSize, zdata.data(), static_cast<uLong>(zdata.size())), Z_OK);
  EXPECT_EQ(rawSize, expected);
  for (std::size_t y = 0; y < 300; ++y) EXPECT_LE(raw[y * (1 + 700 * 6)], 4) << "filter type of row " << y;

  const std::vector<unsigned char> linear = encodePng(m, 16, {});
  EXPECT_EQ(std::search(linear.begin(), linear.end(), "sRGB", "sRGB" + 4), linear.end()) << "linear data carries no sRGB chunk";
  const unsigned char gamma1[] = {'g', 'A', 'M', 'A', 0, 1, 0x86, 0xA0};
  EXPECT_NE(std::search(linear.begin(), linear.end(), gamma1, gamma1 + 8), linear.end()) << "gAMA 1.0 for linear data";
}

TEST(PngEncoder, TheBytesDoNotDependOnTheThreadCount) {
  const cv::Mat m = mixedContent(1024, 400, 3, 9);
  const int threads = cv::getNumThreads();
  const std::vector<unsigned char> many = encodePng(m, 16, {});
  cv::setNumThreads(1);
  const std::vector<unsigned char> one = encodePng(m, 16, {});
  cv::setNumThreads(threads);
  EXPECT_EQ(many, one);
}

TEST(PngEncoder, BadRequestsAreRefused) {
  EXPECT_THROW(encodePng(cv::Mat(), 16, {}), std::invalid_argument);
  EXPECT_THROW(encodePng(cv::Mat(4, 4, CV_8UC3), 16, {}), std::invalid_argument);
  EXPECT_THROW(encodePng(cv::Mat(4, 4, CV_32FC3), 12, {}), std::invalid_argument);
}
