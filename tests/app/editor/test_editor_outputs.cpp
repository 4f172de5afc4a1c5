// The editor's outputs: File -> Cook Outputs and "Export output", driven on
// the real window.
#include <gtest/gtest.h>

#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>

#include "EditorModel.h"
#include "EditorTestSupport.h"
#include "actions/OutputActions.h"
#include "io/ImageFile.h"
#include "support/GltfValidator.h"

using namespace skg;
using namespace skg::test;

namespace {

std::filesystem::path smallGraph() { return fixtures() / "editor_small.json"; }

bool waitOutputs(MainWindow& w, double seconds = 180) {
  return waitFor([&] { return !w.outputs().cook().running(); }, seconds);
}

void closeMessageBoxes() {
  for (QWidget* top : QApplication::topLevelWidgets())
    if (auto* box = qobject_cast<QMessageBox*>(top)) box->close();
}

}  // namespace

TEST(EditorOutputs, FileMenuHasCookOutputsOnCtrlE) {
  auto w = openWindow(smallGraph());
  QAction* found = nullptr;
  for (QAction* menu : w->menuBar()->actions())
    if (menu->menu())
      for (QAction* a : menu->menu()->actions())
        if (a->text().contains("Cook Outputs")) found = a;
  ASSERT_TRUE(found);
  EXPECT_EQ(found->shortcut(), QKeySequence("Ctrl+E"));
}

TEST(EditorOutputs, CookOutputsWritesEverySinkAndSummarisesTheFilesWritten) {
  auto w = openWindow(smallGraph());
  std::string png, glb;
  ASSERT_EQ(w->model().addNode("SaveImage", {900, 0}, &png), "");
  ASSERT_EQ(w->model().addNode("SaveMesh", {900, 120}, &glb), "");
  ASSERT_EQ(w->model().connectPorts("grow", "normals", png, "image"), "");
  ASSERT_EQ(w->model().connectPorts("head", "mesh", glb, "mesh"), "");
  ASSERT_EQ(w->model().setParam(png, "path", ParamValue(std::string("maps/grown.png"))), "");
  ASSERT_EQ(w->model().setParam(glb, "path", ParamValue(std::string("head.glb"))), "");
  TempDir out;
  ASSERT_EQ(w->outputs().cookOutputsInto(out.path()), "");
  EXPECT_NE(w->outputs().cookOutputsInto(out.path()), "") << "a second cook while one runs is refused with the reason";
  ASSERT_TRUE(waitOutputs(*w));
  const OutputCookSummary& s = w->outputs().cook().lastSummary();
  EXPECT_TRUE(s.failures.empty()) << s.text().toStdString();
  ASSERT_EQ(s.filesWritten.size(), 2u) << s.text().toStdString();
  EXPECT_TRUE(std::filesystem::exists(out / "maps/grown.png"));
  EXPECT_TRUE(std::filesystem::exists(out / "head.glb"));
  EXPECT_TRUE(s.text().contains("grown.png")) << s.text().toStdString();
  EXPECT_TRUE(w->lastMessage().contains("2 file(s) written")) << w->lastMessage().toStdString();
  // Per-node progress: the sinks and every node upstream of them (mold, ps, flat, grow, head), counted to the end.
  waitFor([&] { return w->outputs().lastProgress().first == 7; }, 10);
  EXPECT_EQ(w->outputs().lastProgress(), std::make_pair(7, 7));
  closeMessageBoxes();
  EXPECT_FALSE(w->model().isModified() && w->model().graph().nodes().count("export_grow_normals")) << "the graph is not changed";
}

TEST(EditorOutputs, ExportThisOutputWritesTheFormatAndEncodingChosen) {
  auto w = openWindow(smallGraph());
  QMenu menu;
  w->outputs().addToNodeMenu(&menu, "grow");
  bool offered = false;
  for (QAction* a : menu.actions()) offered = offered || a->text() == "Export output 'normals'…";
  EXPECT_TRUE(offered);
  TempDir out;
  const std::size_t nodesBefore = w->model().graph().nodes().size();
  ExportChoice exr{out / "grown_dx.exr", "half", "directx", "raw"};
  ASSERT_EQ(w->outputs().exportOutput("grow", "normals", exr), "");
  ASSERT_TRUE(waitOutputs(*w));
  ExportChoice png{out / "grown_gl.png", "8", "opengl", "encoded"};
  ASSERT_EQ(w->outputs().exportOutput("grow", "normals", png), "");
  ASSERT_TRUE(waitOutputs(*w));
  ImageReadInfo info;
  const cv::Mat raw = readImageFile(out / "grown_dx.exr", ColorSpace::Linear, &info);
  EXPECT_TRUE(info.fileIsFloat);
  EXPECT_EQ(info.fileBits, 16) << "half";
  const cv::Mat enc = readImageFile(out / "grown_gl.png", ColorSpace::Linear, &info);
  EXPECT_EQ(info.fileBits, 8);
  // Same normals: the EXR holds raw xyz with Y negated (DirectX), the PNG (n+1)/2 with Y up.
  const cv::Vec3f r = raw.at<cv::Vec3f>(40, 60), e = enc.at<cv::Vec3f>(40, 60);
  EXPECT_NEAR(r[0], 2 * e[0] - 1, 0.01);
  EXPECT_NEAR(r[1], -(2 * e[1] - 1), 0.01);
  EXPECT_EQ(w->model().graph().nodes().size(), nodesBefore) << "exporting does not add nodes to the graph";
  // A mesh output exports through SaveMesh, and a real glTF client accepts it.
  ASSERT_EQ(w->outputs().exportOutput("head", "mesh", {out / "head.glb"}), "");
  ASSERT_TRUE(waitOutputs(*w));
  closeMessageBoxes();
  SKG_EXPECT_VALID_GLTF(out / "head.glb");
}

TEST(EditorOutputs, AFailedExportNamesTheProblem) {
  auto w = openWindow(smallGraph());
  TempDir out;
  // PNG cannot hold raw float normals: the sink's own message comes back.
  ASSERT_EQ(w->outputs().exportOutput("grow", "normals", {out / "bad.png", "16", "opengl", "raw"}), "");
  ASSERT_TRUE(waitOutputs(*w));
  const OutputCookSummary& s = w->outputs().cook().lastSummary();
  ASSERT_EQ(s.failures.size(), 1u) << s.text().toStdString();
  EXPECT_NE(s.failures[0].find("raw normals need a float file"), std::string::npos) << s.failures[0];
  closeMessageBoxes();
  EXPECT_NE(w->outputs().exportOutput("bake", "frames", {out / "f.png"}), "") << "frames are not an image";
}
