#include <sys/stat.h>

#include <fstream>

#include <gtest/gtest.h>
#include <OpenImageIO/imageio.h>

#include "BuiltinNodes.h"
#include "graph_runtime/Runtime.h"
#include "io/ImageFile.h"
#include "io/NormalEncoding.h"
#include "support/TestPaths.h"

using namespace skg;

namespace {

cv::Mat randomUnitNormals(int w, int h, int seed) {
  cv::RNG rng(seed);
  cv::Mat n(h, w, CV_32FC3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      cv::Vec3f v(rng.uniform(-1.f, 1.f), rng.uniform(-1.f, 1.f), rng.uniform(0.1f, 1.f));
      n.at<cv::Vec3f>(y, x) = v / std::sqrt(v.dot(v));
    }
  return n;
}

double maxAngleDeg(const cv::Mat& a, const cv::Mat& b) {
  double worst = 0;
  for (int y = 0; y < a.rows; ++y)
    for (int x = 0; x < a.cols; ++x) {
      // atan2(|a x b|, a.b) in double: acos of a float dot cannot resolve 0.01 degrees.
      const cv::Vec3d u = a.at<cv::Vec3f>(y, x), v = b.at<cv::Vec3f>(y, x);
      worst = std::max(worst, std::atan2(cv::norm(u.cross(v)), u.dot(v)) * 180.0 / CV_PI);
    }
  return worst;
}

}  // namespace

TEST(ImageFile, SrgbTransferRoundTripsAndMatchesKnownValues) {
  cv::Mat m(1, 3, CV_32FC1);
  m.at<float>(0) = 0.5f;
  m.at<float>(1) = 0.0f;
  m.at<float>(2) = 1.0f;
  cv::Mat lin = m.clone();
  srgbToLinearInPlace(lin);
  EXPECT_NEAR(lin.at<float>(0), 0.21404f, 1e-4);  // sRGB 0.5 is 21.4 % linear
  EXPECT_EQ(lin.at<float>(2), 1.0f);
  linearToSrgbInPlace(lin);
  EXPECT_LT(cv::norm(lin, m, cv::NORM_INF), 1e-5);
}

TEST(ImageFile, SixteenBitPngKeepsNormalsWithinAHundredthOfADegree) {
  test::TempDir dir;
  const cv::Mat n = randomUnitNormals(64, 32, 1);
  ImageWriteOptions opts;
  opts.isData = true;
  writeImageFile(dir / "n.png", encodeNormals(n, NormalConvention::OpenGL), opts);
  ImageReadInfo info;
  const cv::Mat back = decodeNormals(readImageFile(dir / "n.png", ColorSpace::Linear, &info), NormalConvention::OpenGL);
  EXPECT_EQ(info.fileBits, 16) << "normal maps are 16-bit by default";
  EXPECT_LT(maxAngleDeg(n, back), 0.01);
  // 8-bit only when asked, and it is visibly coarser.
  opts.bitDepth = BitDepth::U8;
  writeImageFile(dir / "n8.png", encodeNormals(n, NormalConvention::OpenGL), opts);
  const cv::Mat back8 = decodeNormals(readImageFile(dir / "n8.png", ColorSpace::Linear), NormalConvention::OpenGL);
  EXPECT_GT(maxAngleDeg(n, back8), 0.1);
  EXPECT_LT(maxAngleDeg(n, back8), 1.5);
}

TEST(ImageFile, FloatExrIsExact) {
  test::TempDir dir;
  const cv::Mat n = randomUnitNormals(16, 16, 2);
  ImageWriteOptions opts;
  opts.isData = true;
  writeImageFile(dir / "n.exr", n, opts);
  ImageReadInfo info;
  const cv::Mat back = readImageFile(dir / "n.exr", ColorSpace::Auto, &info);
  EXPECT_TRUE(info.fileIsFloat);
  EXPECT_EQ(info.fileBits, 32);
  EXPECT_EQ(cv::norm(n, back, cv::NORM_INF), 0.0);
}

TEST(ImageFile, DirectXConventionNegatesGreen) {
  cv::Mat n(1, 1, CV_32FC3, cv::Scalar(0.0f, 0.6f, 0.8f));
  const cv::Mat gl = encodeNormals(n, NormalConvention::OpenGL);
  const cv::Mat dx = encodeNormals(n, NormalConvention::DirectX);
  EXPECT_NEAR(gl.at<cv::Vec3f>(0, 0)[1], 0.8f, 1e-6);
  EXPECT_NEAR(dx.at<cv::Vec3f>(0, 0)[1], 0.2f, 1e-6);
  EXPECT_NEAR(decodeNormals(dx, NormalConvention::DirectX).at<cv::Vec3f>(0, 0)[1], 0.6f, 1e-6);
}

TEST(ImageFile, BadRequestsAndFilesAreRefusedNamingTheFile) {
  test::TempDir dir;
  cv::Mat img(4, 4, CV_32FC3, cv::Scalar(0.5, 0.5, 0.5));
  ImageWriteOptions sixteen;
  sixteen.bitDepth = BitDepth::U16;
  try {
    writeImageFile(dir / "x.jpg", img, sixteen);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("x.jpg"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("8 bits"), std::string::npos);
  }
  std::ofstream(dir / "junk.png") << "this is not a png";
  try {
    readImageFile(dir / "junk.png", ColorSpace::Auto);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("junk.png"), std::string::npos);
  }
  EXPECT_THROW(readImageFile(dir / "missing.png", ColorSpace::Auto), std::runtime_error);
  cv::Mat nan(2, 2, CV_32FC3, cv::Scalar(0, 0, 0));
  nan.at<cv::Vec3f>(1, 1)[0] = std::numeric_limits<float>::quiet_NaN();
  writeImageFile(dir / "nan.exr", nan, ImageWriteOptions{});
  try {
    readImageFile(dir / "nan.exr", ColorSpace::Auto);
    FAIL() << "NaN pixels were accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("NaN"), std::string::npos);
  }
}

TEST(ImageFile, DevicesFifosAndLinksToThemAreRefusedWithoutBeingOpened) {
  test::TempDir dir;
  std::filesystem::create_symlink("/dev/urandom", dir / "noise.png");
  ASSERT_EQ(::mkfifo((dir / "pipe.exr").c_str(), 0600), 0);
  for (const std::filesystem::path& p : {std::filesystem::path("/dev/zero"), dir / "noise.png", dir / "pipe.exr"}) {
    try {
      readImageFile(p, ColorSpace::Auto);
      ADD_FAILURE() << p << " was read";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(p.string() + ": not a regular file"), std::string::npos) << e.what();
    }
  }
}

TEST(ImageFile, TruncatedTiffAndJpegFilesAreRefusedAtEveryCutNamingTheFile) {
  // OpenImageIO returns success for these and fills the missing rows with
  // zeros; only its error state tells. Three TIFF layouts and a JPEG, each cut
  // at six points: 24 files, none may load.
  test::TempDir dir;
  cv::Mat noise(150, 200, CV_32FC3);
  cv::randu(noise, 0.0f, 1.0f);
  struct Layout {
    std::string name;
    OIIO::TypeDesc type;
    std::string compression;
    int tile;
  };
  const std::vector<Layout> layouts{{"strips.tif", OIIO::TypeDesc::UINT16, "none", 0},
                                    {"zip.tif", OIIO::TypeDesc::UINT16, "zip", 0},
                                    {"tiled.tif", OIIO::TypeDesc::UINT16, "zip", 64},
                                    {"photo.jpg", OIIO::TypeDesc::UINT8, "", 0}};
  int refused = 0;
  for (const Layout& l : layouts) {
    const auto full = dir / l.name;
    auto out = OIIO::ImageOutput::create(full.string());
    OIIO::ImageSpec spec(noise.cols, noise.rows, 3, l.type);
    if (!l.compression.empty()) spec.attribute("compression", l.compression);
    if (l.tile) spec.tile_width = spec.tile_height = l.tile;
    ASSERT_TRUE(out->open(full.string(), spec) && out->write_image(OIIO::TypeDesc::FLOAT, noise.data) && out->close());
    ASSERT_NO_THROW(readImageFile(full, ColorSpace::Linear)) << l.name << " whole";
    const std::string bytes = test::readText(full);
    for (const int percent : {10, 30, 50, 70, 90, 99}) {
      const auto cut = dir / ("cut" + std::to_string(percent) + "_" + l.name);
      std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() * percent / 100);
      try {
        readImageFile(cut, ColorSpace::Linear);
        ADD_FAILURE() << cut.filename() << " loaded";
      } catch (const std::runtime_error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find(cut.filename().string()), std::string::npos) << m;
        EXPECT_TRUE(m.find("truncated or damaged") != std::string::npos || m.find("cannot read") != std::string::npos) << m;
        ++refused;
      }
    }
  }
  EXPECT_EQ(refused, 24);
}

namespace {

std::uint32_t crc32Of(const unsigned char* data, std::size_t n) {
  std::uint32_t c = 0xffffffffu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= data[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return ~c;
}

void putBigEndian(std::string& s, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s[at + i] = static_cast<char>((v >> (24 - 8 * i)) & 0xff);
}

}  // namespace

TEST(ImageFile, AHeaderDeclaringMoreThanTheMemoryLimitIsRefusedBeforeAllocating) {
  test::TempDir dir;
  writeImageFile(dir / "small.png", cv::Mat(4, 4, CV_32FC3, cv::Scalar(0.5, 0.5, 1)), {});
  std::string png;
  {
    std::ifstream in(dir / "small.png", std::ios::binary);
    png.assign(std::istreambuf_iterator<char>(in), {});
  }
  // IHDR follows the 8-byte signature: length, "IHDR", width, height, ..., CRC.
  ASSERT_EQ(png.substr(12, 4), "IHDR");
  putBigEndian(png, 16, 200000);
  putBigEndian(png, 20, 150000);
  putBigEndian(png, 29, crc32Of(reinterpret_cast<const unsigned char*>(png.data()) + 12, 17));
  std::ofstream(dir / "huge.png", std::ios::binary) << png;
  try {
    readImageFile(dir / "huge.png", ColorSpace::Linear);
    FAIL() << "a 200000 x 150000 header was read";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    for (const char* part : {"huge.png", "200000 x 150000", "GiB", "--max-memory-gb"})
      EXPECT_NE(m.find(part), std::string::npos) << part << " in: " << m;
  }
  // The budget is the caller's (--max-memory-gb): 4 x 4 x 3 floats fit 1 MiB, not 100 bytes.
  const cv::Mat fits = readImageFile(dir / "small.png", ColorSpace::Linear, nullptr, 1 << 20);
  EXPECT_EQ(fits.cols, 4);
  EXPECT_THROW(readImageFile(dir / "small.png", ColorSpace::Linear, nullptr, 100), std::runtime_error);
}

TEST(ImageNodes, LoadAndSaveThroughTheGraph) {
  NodeRegistry registry;
  registerBuiltinNodes(registry);
  test::TempDir dir;
  cv::Mat img(8, 8, CV_32FC3);
  cv::randu(img, 0.0f, 1.0f);
  writeImageFile(dir / "in.exr", img, ImageWriteOptions{BitDepth::Float, ColorSpace::Linear, false});
  Graph g(registry);
  g.baseDir = dir.path();
  g.addNode("LoadImage", "load");
  g.setParamJson("load", "path", "in.exr");
  g.addNode("SaveImage", "png");
  g.setParamJson("png", "path", "out.png");
  g.connect("load.image", "png.image");
  MemoryCache mem(1 << 20);
  Evaluator ev(mem);
  CookOptions opts;
  opts.outputs.root = dir.path();
  const CookResult r = ev.cook(g, {"png"}, opts);
  ASSERT_TRUE(r.ok) << r.nodes.at("png").message << r.nodes.at("load").message;
  ASSERT_EQ(r.nodes.at("png").filesWritten.size(), 1u);
  // Written as sRGB 16-bit, read back as linear: equal within quantisation.
  const cv::Mat back = readImageFile(dir / "out.png", ColorSpace::Auto);
  EXPECT_LT(cv::norm(back, img, cv::NORM_INF), 2e-4);
}
