// What the 3D preview says when it has no head: a LafortuneView with nothing
// linked asks for a mesh and frames (it used to say "cooking the head…"
// forever), and a failure upstream is named with its reason.
#include <gtest/gtest.h>

#include "EditorTestSupport.h"
#include "CookScheduler.h"
#include "PreviewWidget.h"

using namespace skg;
using namespace skg::test;

TEST(EditorPreviewStatus, AnUnlinkedViewAsksForAHeadAndAFailureUpstreamIsNamed) {
  TempDir dir;
  writeBytes(dir / "alone.json", R"({"format": "skingraph", "version": 2, "nodes": [
    {"id": "render", "type": "LafortuneView", "ui": {"x": 0, "y": 0}}], "links": []})");
  auto w = openWindow(dir / "alone.json");
  ASSERT_TRUE(waitFor([&] { return !w->scheduler().busy(); }, 60));
  EXPECT_TRUE(w->preview().statusText().contains("link a mesh and its frames")) << w->preview().statusText().toStdString();
  EXPECT_FALSE(w->preview().statusText().contains("cooking"));

  writeBytes(dir / "broken.json", R"({"format": "skingraph", "version": 2, "nodes": [
    {"id": "mesh", "type": "LoadMesh", "params": {"path": "no/such/head.glb"}, "ui": {"x": 0, "y": 0}},
    {"id": "bake", "type": "TangentBake", "ui": {"x": 250, "y": 0}},
    {"id": "render", "type": "LafortuneView", "ui": {"x": 500, "y": 0}}],
    "links": [{"from": "mesh.mesh", "to": "bake.mesh"}, {"from": "bake.mesh", "to": "render.mesh"},
              {"from": "bake.frames", "to": "render.frames"}]})");
  ASSERT_TRUE(w->openFile(dir / "broken.json"));
  ASSERT_TRUE(waitFor([&] { return w->preview().statusText().contains("no head: mesh:"); }, 60)) << w->preview().statusText().toStdString();
}
