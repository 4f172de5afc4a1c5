// The 3D view for any map: a graph without a LafortuneView shows the default
// head; a selected node's normal map goes on it as the fine structure and an
// image as the albedo; the viewer's lighting presets (environments made in
// code, an HDR file, a flash), background and turntable.
#include <gtest/gtest.h>

#include "EditorTestSupport.h"
#include "CookScheduler.h"
#include "EditorModel.h"
#include "GraphScene.h"
#include "PreviewWidget.h"
#include "io/ImageFile.h"

using namespace skg;
using namespace skg::test;

namespace {

// A mold's photometric stereo, and the albedo's first channel as a grey image: no LafortuneView.
constexpr const char* kCapture = R"({"format": "skingraph", "version": 2, "nodes": [
  {"id": "mold", "type": "VirtualMold", "params": {"size": 128, "seed": 3}, "ui": {"x": 0, "y": 0}},
  {"id": "ps", "type": "PhotometricStereo", "ui": {"x": 250, "y": 0}},
  {"id": "grey", "type": "ChannelExtract", "ui": {"x": 500, "y": 0}}],
  "links": [{"from": "mold.photos", "to": "ps.photos"}, {"from": "ps.albedo", "to": "grey.image"}]})";

const Value* output(MainWindow& w, const std::string& node, std::size_t index) {
  CachedResultPtr r = w.scheduler().result(node);
  return r && r->outputs.size() > index ? r->outputs[index].get() : nullptr;
}

}  // namespace

TEST(EditorMapPreview, ASelectedMapIsShownOnTheDefaultHeadWithoutALafortuneView) {
  TempDir dir;
  writeBytes(dir / "capture.json", kCapture);
  auto w = openWindow(dir / "capture.json");
  PreviewWidget& p = w->preview();
  // Nothing selected: the default head, flat, rather than a black panel.
  ASSERT_TRUE(waitFor([&] { return p.hasHead() && p.framesDrawn() > 0; }, 60)) << p.statusText().toStdString();
  EXPECT_TRUE(p.showsDefaultHead());
  EXPECT_FALSE(p.hasNormalMap());
  EXPECT_TRUE(p.statusText().contains("default head")) << p.statusText().toStdString();
  const QImage flat = previewImage(*w);

  w->scene().selectNodes({"ps"});
  EXPECT_EQ(p.mapNode(), "ps");
  ASSERT_TRUE(waitFor([&] { return p.shownNormalMap() && p.shownNormalMap() == output(*w, "ps", 0); }, 60)) << p.statusText().toStdString();
  const QImage bumped = previewImage(*w);
  EXPECT_GT(meanAbsDifference(flat, bumped), 0.3) << "the mold's normals show on the head";
  EXPECT_TRUE(p.statusText().contains("ps on the default head")) << p.statusText().toStdString();

  // An image goes on as the albedo, with flat normals.
  w->scene().selectNodes({"grey"});
  ASSERT_TRUE(waitFor([&] { return p.shownAlbedo() && p.shownAlbedo() == output(*w, "grey", 0); }, 60)) << p.statusText().toStdString();
  EXPECT_FALSE(p.hasNormalMap());

  // Nothing selected again: back to the bare head; with "follow selection" off, selecting changes nothing.
  w->scene().selectNodes({});
  EXPECT_EQ(p.mapNode(), "");
  p.setFollowSelection(false);
  w->scene().selectNodes({"ps"});
  EXPECT_EQ(p.mapNode(), "");
}

TEST(EditorMapPreview, LightingPresetsBackgroundAndTurntable) {
  TempDir dir;
  writeBytes(dir / "capture.json", kCapture);
  auto w = openWindow(dir / "capture.json");
  PreviewWidget& p = w->preview();
  w->scene().selectNodes({"ps"});
  // The default head is built off the UI thread: wait for it too.
  ASSERT_TRUE(waitFor([&] {
    p.update();
    return p.hasNormalMap() && p.hasHead() && !w->scheduler().busy();
  }, 60));
  auto frameAfter = [&](const std::function<void()>& change) {
    change();
    EXPECT_TRUE(waitFor([&] { return p.lightingReady(); }, 60)) << p.statusText().toStdString();
    const int frames = p.framesDrawn();
    p.update();
    EXPECT_TRUE(waitFor([&] { return p.framesDrawn() > frames; }, 10));
    return previewImage(*w);
  };
  const QImage graphLights = frameAfter([] {});
  const QImage studio = frameAfter([&] { p.setLighting(LightingPreset::Studio); });
  EXPECT_GT(meanAbsDifference(graphLights, studio), 2.0);
  const QImage overcast = frameAfter([&] { p.setLighting(LightingPreset::Overcast); });
  EXPECT_GT(meanAbsDifference(studio, overcast), 1.0);
  const QImage flash = frameAfter([&] { p.setLighting(LightingPreset::Flash); });
  EXPECT_GT(meanAbsDifference(overcast, flash), 1.0);

  // The background: the flat colours, and the environment behind the head (a corner is never the head).
  const QImage grey = frameAfter([&] { p.setBackground(PreviewWidget::Background::Grey); });
  EXPECT_NEAR(qRed(grey.pixel(2, 2)), 92, 2);  // 0.36 of 255
  const QImage behind = frameAfter([&] {
    p.setLighting(LightingPreset::Studio);
    p.setBackground(PreviewWidget::Background::Environment);
  });
  EXPECT_NE(behind.pixel(2, 2), grey.pixel(2, 2));

  // An HDR file: a bad one names itself and leaves the lighting as it was; a good one is used.
  p.setEnvironmentFile(dir / "missing.exr");
  ASSERT_TRUE(waitFor([&] { return p.statusText().contains("missing.exr"); }, 30)) << p.statusText().toStdString();
  EXPECT_EQ(p.lighting(), LightingPreset::Studio);
  writeImageFile(dir / "sky.exr", cv::Mat(64, 128, CV_32FC3, cv::Scalar(0.2, 0.3, 0.9)), ImageWriteOptions{});
  p.setEnvironmentFile(dir / "sky.exr");
  ASSERT_TRUE(waitFor([&] { return p.lighting() == LightingPreset::File; }, 30)) << p.statusText().toStdString();
  const QImage sky = frameAfter([] {});
  EXPECT_GT(qBlue(sky.pixel(2, 2)), qRed(sky.pixel(2, 2)) + 40) << "the blue sky is behind the head";

  // The turntable turns the head without touching the graph.
  const QImage still = frameAfter([] {});
  p.setTurntable(true);
  const int frames = p.framesDrawn();
  ASSERT_TRUE(waitFor([&] { return p.framesDrawn() > frames + 10; }, 10));
  p.setTurntable(false);
  EXPECT_GT(meanAbsDifference(still, previewImage(*w)), 0.5);
  EXPECT_FALSE(w->model().isModified());
}
