// skingraph-cook with --cache-dir as a pipeline re-runs it: unchanged sinks are
// not rewritten, the folder stays under --cache-max-gb, and --fingerprint
// content shares entries between copies of the same data.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "CookCliFixture.h"
#include "io/ImageFile.h"
#include "support/TestPaths.h"

using namespace skg;
namespace fs = std::filesystem;

namespace {

std::uint64_t folderBytes(const fs::path& dir) {
  std::uint64_t total = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) total += e.file_size();
  return total;
}

}  // namespace

TEST_F(CookCli, AnUnchangedSinkIsNotRewrittenUntilItsFileOrAnInputChanges) {
  const std::string base = d("graph.json") + " --output-dir " + d("out") + " --cache-dir " + d("cache") + " --report " + d("report.json");
  auto r = cook(base);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(report()["computed"], 3);
  const fs::path png = dir / "out" / "albedo.png", exr = dir / "out" / "albedo_copy.exr";
  const auto pngTime = fs::last_write_time(png), exrTime = fs::last_write_time(exr);

  r = cook(base);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(report()["computed"], 0);
  EXPECT_EQ(report()["up_to_date"], 2);
  EXPECT_EQ(report()["nodes"]["save"]["status"], "up-to-date");
  EXPECT_EQ(report()["nodes"]["load"]["status"], "skipped") << "nothing upstream of an up-to-date sink is read";
  EXPECT_EQ(report()["nodes"]["save"]["files"][0], png.string()) << "the report still names the output";
  EXPECT_NE(r.output.find("2 sink(s) up to date"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("up to date (not rewritten):"), std::string::npos) << r.output;
  EXPECT_EQ(fs::last_write_time(png), pngTime);
  EXPECT_EQ(fs::last_write_time(exr), exrTime);

  r = cook(base + " --force");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(report()["nodes"]["save"]["status"], "computed");
  EXPECT_EQ(report()["nodes"]["load"]["status"], "cached") << "--force rewrites the sinks, the cache still serves their inputs";

  fs::remove(png);
  r = cook(base);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(report()["nodes"]["save"]["status"], "computed") << "a deleted output is written again";
  EXPECT_EQ(report()["nodes"]["save_exr"]["status"], "up-to-date");
  EXPECT_TRUE(fs::exists(png));

  cv::Mat other(16, 16, CV_32FC3, cv::Scalar(0.5f, 0.25f, 0.125f));  // the input changes
  writeImageFile(dir / "albedo.exr", other, ImageWriteOptions{BitDepth::Float, ColorSpace::Linear, false});
  r = cook(base);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(report()["nodes"]["save"]["status"], "computed");
  EXPECT_EQ(report()["nodes"]["save_exr"]["status"], "computed");
  const cv::Mat back = readImageFile(exr, ColorSpace::Linear);
  EXPECT_NEAR(back.at<cv::Vec3f>(3, 3)[1], 0.25f, 1e-6f);
}

TEST_F(CookCli, TheCacheFolderStaysUnderItsLimit) {
  // A 64x64 float image is 48 KiB an entry; the limit leaves room for about two.
  cv::Mat img(64, 64, CV_32FC3);
  cv::randu(img, 0.0f, 1.0f);
  writeImageFile(dir / "albedo.exr", img, ImageWriteOptions{BitDepth::Float, ColorSpace::Linear, false});
  const double limitGB = 100.0 * 1024 / double(1ull << 30);
  for (int seed = 0; seed < 6; ++seed) {
    writeGraph("chain.json", R"({"format":"skingraph","version":2,"nodes":[
      {"id":"load","type":"LoadImage","params":{"path":"albedo.exr"}},
      {"id":"blur","type":"Levels","params":{"gamma":)" + std::to_string(1.0 + 0.1 * seed) + R"(}},
      {"id":"save","type":"SaveImage","params":{"path":"out.exr"}}],
     "links":[{"from":"load.image","to":"blur.image"},{"from":"blur.image","to":"save.image"}]})");
    auto r = cook(d("chain.json") + " --output-dir " + d("out") + " --cache-dir " + d("cache") + " --cache-max-gb " + std::to_string(limitGB));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_LE(folderBytes(dir / "cache"), 100u * 1024) << "after cook " << seed;
  }
  auto r = cook(d("graph.json") + " --cache-dir " + d("cache") + " --cache-max-gb 0");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("--cache-max-gb: '0' is not a size in GiB"), std::string::npos) << r.output;
  r = cook(d("graph.json") + " --fingerprint bytes");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("--fingerprint: expected stat or content, got 'bytes'"), std::string::npos) << r.output;
}

TEST_F(CookCli, ContentFingerprintsShareEntriesBetweenCopiesOfTheData) {
  // The same shot mounted at two paths, as two farm machines see it.
  for (const char* mount : {"mount_a", "mount_b"}) {
    fs::create_directories(dir / mount);
    fs::copy_file(dir / "albedo.exr", dir / mount / "albedo.exr");
    fs::copy_file(dir / "graph.json", dir / mount / "graph.json");
  }
  const std::string cache = " --cache-dir " + d("cache") + " --only save_exr --report " + d("report.json");
  auto r = cook(d("mount_a/graph.json") + " --output-dir " + d("out_a") + cache + " --fingerprint content");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  r = cook(d("mount_b/graph.json") + " --output-dir " + d("out_b") + cache + " --fingerprint content");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(report()["nodes"]["load"]["status"], "cached") << "same bytes at another path: the same entry";
  r = cook(d("mount_b/graph.json") + " --output-dir " + d("out_c") + cache);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(report()["nodes"]["load"]["status"], "computed") << "by stat, another path is another file";
  EXPECT_EQ(test::readText(dir / "out_a" / "albedo_copy.exr"), test::readText(dir / "out_b" / "albedo_copy.exr"));
}
