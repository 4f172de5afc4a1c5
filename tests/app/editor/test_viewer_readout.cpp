// The 2D viewer's readout: the value under the cursor as stored (float32),
// not the display bytes: a normal's xyz with its tilt and azimuth, an
// image's linear channels, a label; and in the viewer, for a loaded EXR of
// known pixels, also tiled 2x2; and the histogram of known values.
#include <gtest/gtest.h>

#include "EditorTestSupport.h"
#include "GraphScene.h"
#include "ImageViewer.h"
#include "ValueDisplay.h"
#include "graph_runtime/GraphFile.h"
#include "graph_runtime/values/ImageValue.h"
#include "graph_runtime/values/LabelMapValue.h"
#include "graph_runtime/values/MeshValue.h"
#include "graph_runtime/values/NormalMapValue.h"
#include "io/ImageFile.h"

#include <QCheckBox>

using namespace skg;
using namespace skg::test;

namespace {

// A 32x16 EXR of 0.125 0.375 1.5 with (0.0625, 0.75, 3) at (0, 0), loaded and selected in the viewer.
std::unique_ptr<MainWindow> openKnownExr(const TempDir& dir) {
  cv::Mat img(16, 32, CV_32FC3, cv::Scalar(0.125, 0.375, 1.5));
  img.at<cv::Vec3f>(0, 0) = cv::Vec3f(0.0625f, 0.75f, 3.0f);
  ImageWriteOptions o;
  o.isData = true;
  writeImageFile(dir / "known.exr", img, o);
  writeBytes(dir / "g.json", R"({"format": "skingraph", "version": 2, "nodes": [
    {"id": "known", "type": "LoadImage", "params": {"path": "known.exr"}, "ui": {"x": 0, "y": 0}}], "links": []})");
  auto w = openWindow(dir / "g.json");
  w->scene().selectNodes({"known"});
  return w;
}

}  // namespace

TEST(ViewerReadout, ShowsStoredValuesWithTheNormalsAngles) {
  cv::Mat n(2, 4, CV_32FC3, cv::Scalar(0, 0, 1));
  const float s = std::sqrt(0.5f);
  n.at<cv::Vec3f>(1, 3) = cv::Vec3f(0, s, s);  // tilted 45° towards +y
  const NormalMapValue normals(n);
  EXPECT_EQ(describePixel(normals, {0.9, 0.9}), QString("(3, 1)  n (0.00000, 0.70711, 0.70711)  tilt 45.00°  azimuth 90.0°"));
  EXPECT_TRUE(describePixel(normals, {0.1, 0.1}).contains("tilt 0.00°"));
  EXPECT_TRUE(describePixel(normals, {1.0, 0.5}).isEmpty()) << "outside the picture";

  cv::Mat img(3, 3, CV_32FC3, cv::Scalar(0.25, 0.5, 2.0));  // linear, above 1 too: not what a screen byte can say
  EXPECT_EQ(describePixel(ImageValue(img), {0.5, 0.5}), QString("(1, 1)  linear 0.25000 0.50000 2.00000"));
  cv::Mat labels(2, 2, CV_32SC1, cv::Scalar(3));
  EXPECT_EQ(describePixel(LabelMapValue(labels, {}), {0.2, 0.7}), QString("(0, 1)  label 3"));
}

TEST(ViewerReadout, TheViewerReadsTheFloatsOfALoadedExr) {
  TempDir dir;
  auto w = openKnownExr(dir);
  ASSERT_TRUE(waitFor([&] { return !w->viewer().canvas()->image().isNull(); }, 60));
  const QString at00 = w->viewer().readoutAt(QPoint(0, 0));
  EXPECT_TRUE(at00.contains("(0, 0)  linear 0.06250 0.75000 3.00000")) << at00.toStdString();
  const QImage& picture = w->viewer().canvas()->image();
  const QString last = w->viewer().readoutAt(QPoint(picture.width() - 1, picture.height() - 1));
  EXPECT_TRUE(last.contains("(31, 15)  linear 0.12500 0.37500 1.50000")) << last.toStdString();
}

TEST(ViewerReadout, TwoByTwoTilingRepeatsThePictureAndTheReadoutFollows) {
  TempDir dir;
  auto w = openKnownExr(dir);
  ASSERT_TRUE(waitFor([&] { return !w->viewer().canvas()->image().isNull(); }, 60));
  const QSize one = w->viewer().canvas()->image().size();
  w->viewer().tileToggle()->setChecked(true);
  const QImage& four = w->viewer().canvas()->image();
  ASSERT_EQ(four.size(), one * 2);
  EXPECT_EQ(four.pixel(one.width(), one.height()), four.pixel(0, 0)) << "the copy at the bottom right starts like the picture";
  const QString copy = w->viewer().readoutAt(QPoint(one.width(), one.height()));
  EXPECT_TRUE(copy.contains("(0, 0)  linear 0.06250 0.75000 3.00000")) << copy.toStdString();
  // The histogram: every sample of the green channel in the bin of 0.375 (the range is [0, 3] here), but one.
  const ChannelHistogram& h = w->viewer().histogram()->histogram();
  ASSERT_EQ(h.counts.size(), 3u);
  EXPECT_DOUBLE_EQ(h.lo, 0.0);
  EXPECT_DOUBLE_EQ(h.hi, 3.0);
  EXPECT_EQ(h.samples, 16 * 32);
  EXPECT_EQ(h.counts[1][std::size_t(0.375 / 3.0 * 64)], 16 * 32 - 1);
  w->viewer().tileToggle()->setChecked(false);
  EXPECT_EQ(w->viewer().canvas()->image().size(), one);
}

TEST(ViewerReadout, HistogramOfANormalMapSpansMinusOneToOne) {
  cv::Mat n(100, 100, CV_32FC3, cv::Scalar(0, 0, 1));
  const ChannelHistogram h = histogramOf(n, 20, true);
  EXPECT_DOUBLE_EQ(h.lo, -1.0);
  EXPECT_DOUBLE_EQ(h.hi, 1.0);
  EXPECT_EQ(h.counts[0][10], 10000) << "x = 0 in the middle bin";
  EXPECT_EQ(h.counts[2][19], 10000) << "z = 1 in the last";
  const ChannelHistogram big = histogramOf(cv::Mat(4096, 4096, CV_32FC1, cv::Scalar(0.5)), 8, false);
  EXPECT_LE(big.samples, 1000000) << "a large map is sampled";
  EXPECT_GE(big.samples, 250000) << "but not much sparser than it must be";
}

TEST(ViewerReadout, AMeshShowsItsUvLayout) {
  MeshData m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  m.uvs = {{0.25f, 0.25f}, {0.75f, 0.25f}, {0.25f, 0.75f}};
  m.triangles = {{0, 1, 2}};
  DisplayOptions o;
  o.maxSide = 64;
  const QImage img = displayImage(MeshValue(m), o);
  ASSERT_EQ(img.size(), QSize(64, 64)) << "meshes have a picture now, not 'no picture yet'";
  EXPECT_GT(qBlue(img.pixel(32, 48)), 200) << "the edge along v = 0.25 (drawn with v up)";
  EXPECT_GT(qBlue(img.pixel(16, 32)), 200) << "the edge along u = 0.25";
  EXPECT_LT(qBlue(img.pixel(44, 20)), 60) << "outside the triangle stays dark";
}
