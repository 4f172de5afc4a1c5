// The 2D viewer's A/B wipe between two outputs of known pixels (the picture
// and the readout follow the side of the line), and the tangent frames'
// picture over the mesh's UV layout.
#include <gtest/gtest.h>

#include <QComboBox>

#include "EditorTestSupport.h"
#include "GraphScene.h"
#include "ImageViewer.h"
#include "ValueDisplay.h"
#include "graph_runtime/values/MeshValue.h"
#include "graph_runtime/values/TangentFramesValue.h"
#include "io/ImageFile.h"
#include "mesh/DefaultHead.h"
#include "mesh/TangentBake.h"

using namespace skg;
using namespace skg::test;

TEST(ViewerCompare, AnABWipeShowsAndReadsEachSideOfTheLine) {
  TempDir dir;
  ImageWriteOptions o;
  o.isData = true;
  writeImageFile(dir / "a.exr", cv::Mat(16, 32, CV_32FC3, cv::Scalar::all(0.125)), o);
  writeImageFile(dir / "b.exr", cv::Mat(8, 16, CV_32FC3, cv::Scalar::all(0.75)), o);  // another size: shown at A's
  writeBytes(dir / "g.json", R"({"format": "skingraph", "version": 2, "nodes": [
    {"id": "a", "type": "LoadImage", "params": {"path": "a.exr"}, "ui": {"x": 0, "y": 0}},
    {"id": "b", "type": "LoadImage", "params": {"path": "b.exr"}, "ui": {"x": 0, "y": 200}}], "links": []})");
  auto w = openWindow(dir / "g.json");
  w->scene().selectNodes({"a"});
  ImageViewer& v = w->viewer();
  // The B choices list every picture output of the graph.
  auto* choices = v.findChild<QComboBox*>("compare");
  ASSERT_NE(choices, nullptr);
  EXPECT_GE(choices->findText("B: b.image"), 0);
  v.setCompare("b", 0);
  ASSERT_TRUE(waitFor([&] { return v.canvas()->comparing(); }, 60));
  EXPECT_TRUE(v.readoutAt(QPoint(4, 8)).contains("linear 0.12500")) << v.readoutAt(QPoint(4, 8)).toStdString();
  const QString right = v.readoutAt(QPoint(28, 8));
  EXPECT_TRUE(right.contains("B b:") && right.contains("linear 0.75000")) << right.toStdString();
  EXPECT_TRUE(right.contains("(14, 4)")) << "B's own pixel at the same place";
  // The picture: A left of the line, B right of it.
  v.canvas()->fit();
  const QImage shot = v.canvas()->grab().toImage();
  const QPointF left = v.canvas()->imageToWidget(QPointF(6, 8)), far = v.canvas()->imageToWidget(QPointF(26, 8));
  EXPECT_LT(qGray(shot.pixel(left.toPoint())) + 40, qGray(shot.pixel(far.toPoint())));
  // Moving the wipe to the right puts that place on A's side.
  v.canvas()->setWipe(0.95);
  EXPECT_TRUE(v.readoutAt(QPoint(28, 8)).contains("linear 0.12500"));
  v.setCompare({}, -1);
  EXPECT_FALSE(v.canvas()->comparing());
}

TEST(ViewerCompare, TangentFramesAreDrawnOverTheUvLayout) {
  // Unit: the default head's paper frames, right-handed on the face island.
  const MeshData head = makeDefaultHead();
  const TangentFramesData frames = bakePaperFrames(head);
  const QImage picture = framesPicture(head, frames, 512);
  ASSERT_FALSE(picture.isNull());
  int red = 0, green = 0;
  for (int y = 0; y < picture.height(); ++y)
    for (int x = 0; x < picture.width(); ++x) {
      const QColor c = picture.pixelColor(x, y);
      red += c.red() > 180 && c.green() < 120 && c.blue() < 120;
      green += c.green() > 160 && c.red() < 140 && c.blue() < 150;
    }
  EXPECT_GT(red, 2000);
  EXPECT_GT(green, 2000);
  TangentFramesData wrong = frames;
  wrong.dU.pop_back();
  EXPECT_TRUE(framesPicture(head, wrong, 512).isNull()) << "frames of another mesh have no picture";

  // In the viewer: TangentBake's frames output shows the picture, not "no picture yet".
  TempDir dir;
  writeBytes(dir / "g.json", R"({"format": "skingraph", "version": 2, "nodes": [
    {"id": "head", "type": "DefaultHead", "params": {"albedo_width": 64}, "ui": {"x": 0, "y": 0}},
    {"id": "bake", "type": "TangentBake", "ui": {"x": 250, "y": 0}}], "links": [{"from": "head.mesh", "to": "bake.mesh"}]})");
  auto w = openWindow(dir / "g.json");
  w->scene().selectNodes({"bake"});
  auto* port = w->viewer().findChildren<QComboBox*>().front();
  const int framesIndex = port->findText("frames");
  ASSERT_GE(framesIndex, 0);
  port->setCurrentIndex(framesIndex);
  ASSERT_TRUE(waitFor([&] { return !w->viewer().canvas()->image().isNull(); }, 60));
  EXPECT_EQ(w->viewer().canvas()->image().width(), 1024);
}
