// Bypass in the editor: B on the selected node passes its input through (the
// downstream result is the upstream value itself), the node is drawn
// bypassed, a type that cannot be bypassed is named and left alone, undo
// restores, and the flag is saved.
#include <gtest/gtest.h>

#include <QTest>

#include "EditorTestSupport.h"
#include "CookScheduler.h"
#include "EditorModel.h"
#include "GraphScene.h"
#include "GraphView.h"
#include "NodeItem.h"

using namespace skg;
using namespace skg::test;

TEST(EditorBypass, BPassesTheInputThroughAndUndoRestores) {
  TempDir dir;
  writeBytes(dir / "g.json", R"({"format": "skingraph", "version": 2, "nodes": [
    {"id": "mold", "type": "VirtualMold", "params": {"size": 96, "seed": 5}, "ui": {"x": 0, "y": 0}},
    {"id": "ps", "type": "PhotometricStereo", "ui": {"x": 250, "y": 0}},
    {"id": "flat", "type": "Flatten", "ui": {"x": 500, "y": 0}}],
    "links": [{"from": "mold.photos", "to": "ps.photos"}, {"from": "ps.normals", "to": "flat.normals"}]})");
  auto w = openWindow(dir / "g.json");
  auto value = [&](const std::string& id) -> const Value* {
    CachedResultPtr r = w->scheduler().result(id);
    return r && !r->outputs.empty() ? r->outputs[0].get() : nullptr;
  };
  ASSERT_TRUE(waitFor([&] { return value("flat") && value("ps"); }, 60));
  const Value* flattened = value("flat");
  EXPECT_NE(flattened, value("ps"));

  w->scene().selectNodes({"flat"});
  w->view().setFocus();
  QTest::keyClick(&w->view(), Qt::Key_B);
  EXPECT_TRUE(w->model().graph().node("flat").bypassed);
  EXPECT_TRUE(w->scene().nodeItem("flat")->bypassed());
  EXPECT_TRUE(w->lastMessage().contains("Bypassed flat")) << w->lastMessage().toStdString();
  EXPECT_EQ(w->model().undoStack().undoText(), "Bypass flat");
  ASSERT_TRUE(waitFor([&] { return value("flat") && value("flat") == value("ps"); }, 60)) << "flat passes ps's normals through";

  // PhotometricStereo takes photographs and gives normals: nothing to pass through.
  w->scene().selectNodes({"ps"});
  QTest::keyClick(&w->view(), Qt::Key_B);
  EXPECT_FALSE(w->model().graph().node("ps").bypassed);
  EXPECT_TRUE(w->lastMessage().contains("PhotometricStereo cannot be bypassed")) << w->lastMessage().toStdString();

  // Saved with the flag; undo brings the node back (its earlier result is a cache hit).
  ASSERT_TRUE(w->saveTo(dir / "saved.json"));
  EXPECT_NE(readText(dir / "saved.json").find("\"bypass\": true"), std::string::npos);
  w->model().undoStack().undo();
  EXPECT_FALSE(w->model().graph().node("flat").bypassed);
  EXPECT_FALSE(w->scene().nodeItem("flat")->bypassed());
  ASSERT_TRUE(waitFor([&] { return value("flat") && value("flat") != value("ps"); }, 60));
}
