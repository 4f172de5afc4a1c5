// SkinGraph's parallel EXR writer against an independent reader (OpenEXR,
// through OpenImageIO): float exact for every channel count and sizes that
// leave a partial last chunk, half rounded as Imath rounds it, the
// attributes readers need, and chunks stored raw where deflate cannot
// shrink them.
#include <gtest/gtest.h>
#include <Imath/half.h>
#include <OpenImageIO/imageio.h>

#include "io/ExrEncoder.h"
#include "support/TestPaths.h"

using namespace skg;

namespace {

// Flat areas (which deflate shrinks), noisy values, and random bit patterns
// (chunks deflate cannot shrink, stored raw), negative values included.
cv::Mat mixedFloats(int w, int h, int channels, int seed) {
  cv::Mat m(h, w, CV_32FC(channels));
  cv::RNG rng(seed);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w * channels; ++x)
      if (y < h / 3) {
        m.ptr<float>(y)[x] = 0.5f;
      } else if (y < 2 * h / 3) {
        m.ptr<float>(y)[x] = float(rng.uniform(-4.0, 4.0)) * (1.0f + float(rng.uniform(0.0, 1e-3)));
      } else {
        // Random sign, exponent (finite) and mantissa: no deflate shrinks these chunks.
        const std::uint32_t bits = (rng.next() & 0x807FFFFFu) | (std::uint32_t(1 + rng.uniform(0, 253)) << 23);
        std::memcpy(&m.ptr<float>(y)[x], &bits, 4);
      }
  return m;
}

cv::Mat readBack(const std::filesystem::path& file, std::vector<std::string>& channelNames, std::string& compression, std::string& software) {
  auto in = OIIO::ImageInput::open(file.string());
  EXPECT_TRUE(in) << OIIO::geterror();
  if (!in) return {};
  const OIIO::ImageSpec& s = in->spec();
  channelNames = s.channelnames;
  compression = s.get_string_attribute("compression");
  software = s.get_string_attribute("Software");
  cv::Mat m(s.height, s.width, CV_32FC(s.nchannels));
  EXPECT_TRUE(in->read_image(0, 0, 0, s.nchannels, OIIO::TypeDesc::FLOAT, m.ptr<float>())) << in->geterror();
  return m;
}

}  // namespace

TEST(ExrEncoder, FloatFilesReadBackExactlyWithTheirChannelsAndAttributes) {
  test::TempDir dir;
  const std::vector<std::vector<std::string>> expectNames{{"Y"}, {"Y", "A"}, {"R", "G", "B"}, {"R", "G", "B", "A"}};
  for (int channels = 1; channels <= 4; ++channels) {
    const cv::Mat m = mixedFloats(517, 101, channels, channels);  // 101 lines: six full chunks and one of 5
    const auto file = dir / ("f" + std::to_string(channels) + ".exr");
    test::writeBytes(file, encodeExr(m, false, {{"Software", "SkinGraph"}}));
    std::vector<std::string> names;
    std::string compression, software;
    const cv::Mat back = readBack(file, names, compression, software);
    ASSERT_EQ(back.size(), m.size());
    EXPECT_EQ(names, expectNames[static_cast<std::size_t>(channels - 1)]);
    EXPECT_EQ(compression, "zip");
    EXPECT_EQ(software, "SkinGraph");
    EXPECT_EQ(cv::norm(back, m, cv::NORM_INF), 0.0) << channels << " channels";
  }
}

TEST(ExrEncoder, HalfFilesHoldImathsRoundingOfEverySample) {
  test::TempDir dir;
  const cv::Mat m = mixedFloats(300, 40, 3, 7);
  test::writeBytes(dir / "h.exr", encodeExr(m, true, {}));
  std::vector<std::string> names;
  std::string compression, software;
  const cv::Mat back = readBack(dir / "h.exr", names, compression, software);
  ASSERT_EQ(back.size(), m.size());
  std::size_t wrong = 0;
  for (int y = 0; y < m.rows; ++y)
    for (int i = 0; i < m.cols * 3; ++i) wrong += back.ptr<float>(y)[i] != float(Imath::half(m.ptr<float>(y)[i]));
  EXPECT_EQ(wrong, 0u);
}

TEST(ExrEncoder, FloatToHalfRoundsToNearestEvenLikeImath) {
  // Known answers at the edges, then ten million floats of every magnitude.
  EXPECT_EQ(floatToHalf(1.0f), 0x3C00);
  EXPECT_EQ(floatToHalf(-0.0f), 0x8000);
  EXPECT_EQ(floatToHalf(65504.0f), 0x7BFF);
  EXPECT_EQ(floatToHalf(65520.0f), 0x7C00) << "halfway past the largest half: infinity";
  EXPECT_EQ(floatToHalf(std::ldexp(1.0f, -24)), 0x0001) << "the smallest subnormal";
  EXPECT_EQ(floatToHalf(std::ldexp(1.0f, -25)), 0x0000) << "halfway to it: ties to even, zero";
  EXPECT_EQ(floatToHalf(1.0f + std::ldexp(1.0f, -11)), 0x3C00) << "tie: to even";
  EXPECT_EQ(floatToHalf(1.0f + 3 * std::ldexp(1.0f, -11)), 0x3C02) << "tie: to even";
  EXPECT_EQ(floatToHalf(std::numeric_limits<float>::infinity()), 0x7C00);
  EXPECT_EQ(floatToHalf(std::numeric_limits<float>::quiet_NaN()) & 0x7C00, 0x7C00);
  EXPECT_NE(floatToHalf(std::numeric_limits<float>::quiet_NaN()) & 0x03FF, 0) << "NaN stays NaN";
  cv::RNG rng(11);
  std::size_t wrong = 0;
  for (int i = 0; i < 10000000; ++i) {
    const std::uint32_t bits = rng.next();
    float f;
    std::memcpy(&f, &bits, 4);
    if (std::isnan(f)) continue;
    wrong += floatToHalf(f) != Imath::half(f).bits();
  }
  EXPECT_EQ(wrong, 0u);
}

TEST(ExrEncoder, BadRequestsAreRefused) {
  EXPECT_THROW(encodeExr(cv::Mat(), false, {}), std::invalid_argument);
  EXPECT_THROW(encodeExr(cv::Mat(4, 4, CV_8UC3), false, {}), std::invalid_argument);
  EXPECT_THROW(encodeExr(cv::Mat(4, 4, CV_32FC(5)), false, {}), std::invalid_argument);
}

TEST(ExrEncoder, CompressesANormalMapAboutAsWellAsOpenExrsOwnZipWriter) {
  // A normal map as the face map is: a flat (0, 0, 1) margin, where the
  // predictor makes runs, around a bumpy field whose low mantissa bytes are
  // noise. The split coder must stay within 3 % of OpenEXR's zlib.
  test::TempDir dir;
  cv::Mat m(256, 512, CV_32FC3, cv::Scalar(0, 0, 1));
  cv::RNG rng(5);
  for (int y = 32; y < 224; ++y)
    for (int x = 64; x < 448; ++x) {
      const cv::Vec3f n(0.3f * std::sin(x * 0.21f) + float(rng.gaussian(0.05)), 0.3f * std::cos(y * 0.17f), 1.0f);
      m.at<cv::Vec3f>(y, x) = n / float(cv::norm(n));
    }
  test::writeBytes(dir / "ours.exr", encodeExr(m, false, {}));
  {
    auto out = OIIO::ImageOutput::create("exr");
    OIIO::ImageSpec spec(m.cols, m.rows, 3, OIIO::TypeDesc::FLOAT);
    spec.attribute("compression", "zip");
    ASSERT_TRUE(out->open((dir / "openexr.exr").string(), spec));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, m.ptr<float>()));
    out->close();
  }
  const auto ours = std::filesystem::file_size(dir / "ours.exr"), theirs = std::filesystem::file_size(dir / "openexr.exr");
  EXPECT_LT(double(ours), 1.03 * double(theirs)) << ours << " bytes against OpenEXR's " << theirs;
  EXPECT_LT(double(ours), 0.8 * double(m.total() * m.elemSize())) << "well below the raw size";
  std::vector<std::string> names;
  std::string compression, software;
  EXPECT_EQ(cv::norm(readBack(dir / "ours.exr", names, compression, software), m, cv::NORM_INF), 0.0);
}
