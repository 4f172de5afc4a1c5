// The inspector: readable labels under group headings, rows shown only when
// their parameter applies (Synthesize's Wei-Levoy settings with method
// wei_levoy), following edits and undo, and a LafortuneView's rows fit a
// 1600x950 window without horizontal scrolling.
#include <gtest/gtest.h>

#include <QLabel>
#include <QScrollBar>

#include "EditorModel.h"
#include "EditorTestSupport.h"
#include "GraphScene.h"
#include "Inspector.h"
#include "ParamEditors.h"

using namespace skg;
using namespace skg::test;

TEST(EditorInspector, RowsFollowTheirVisibilityRulesThroughEditsAndUndo) {
  auto w = openWindow(fixtures() / "editor_small.json");
  w->scene().selectNodes({"grow"});
  ASSERT_EQ(w->inspector().node(), "grow");
  ASSERT_EQ(w->model().graph().node("grow").params.getString("method"), "patch");
  EXPECT_FALSE(w->inspector().rowShown("search")) << "a Wei-Levoy setting while method is patch";
  EXPECT_FALSE(w->inspector().rowShown("neighborhood"));
  EXPECT_TRUE(w->inspector().rowShown("patch"));
  EXPECT_TRUE(w->inspector().rowShown("seed"));
  w->model().setParam("grow", "method", ParamValue(std::string("wei_levoy")));
  EXPECT_TRUE(w->inspector().rowShown("search"));
  EXPECT_FALSE(w->inspector().rowShown("patch"));
  w->model().undoStack().undo();
  EXPECT_FALSE(w->inspector().rowShown("search"));
  EXPECT_TRUE(w->inspector().rowShown("patch"));
}

TEST(EditorInspector, ALafortuneViewHasHeadingsReadableLabelsAndFitsTheWindow) {
  auto w = openWindow(fixtures() / "editor_small.json");
  w->resize(1600, 950);
  w->scene().selectNodes({"render"});
  ASSERT_EQ(w->inspector().node(), "render");
  for (const char* heading : {"group_Image", "group_Shading", "group_Camera", "group_Light 1", "group_Output"})
    EXPECT_NE(w->inspector().findChild<QLabel*>(heading), nullptr) << heading;
  bool readable = false;
  for (QLabel* l : w->inspector().findChildren<QLabel*>())
    if (l->text() == "Fov (°)") readable = true;
  EXPECT_TRUE(readable) << "fov_deg reads as a label";
  waitFor([] { return false; }, 0.2);  // let the layout settle
  EXPECT_EQ(w->inspector().horizontalScrollBar()->maximum(), 0) << "no horizontal scrolling at 1600x950";
}

TEST(EditorInspector, SeveralNodesOfOneTypeAreEditedTogetherAsOneStep) {
  TempDir dir;
  writeBytes(dir / "two.json", R"({"format": "skingraph", "version": 2, "nodes": [
    {"id": "a", "type": "VirtualMold", "params": {"size": 64, "seed": 1, "scale": 1.0}, "ui": {"x": 0, "y": 0}},
    {"id": "b", "type": "VirtualMold", "params": {"size": 64, "seed": 2, "scale": 1.0}, "ui": {"x": 0, "y": 200}},
    {"id": "c", "type": "Flatten", "ui": {"x": 250, "y": 0}}], "links": [{"from": "a.normals", "to": "c.normals"}]})");
  auto w = openWindow(dir / "two.json");
  Inspector& in = w->inspector();
  w->scene().selectNodes({"a", "b"});
  ASSERT_EQ(in.nodes(), (std::vector<std::string>{"a", "b"}));
  EXPECT_TRUE(in.mixed("seed"));
  EXPECT_FALSE(in.mixed("scale"));
  bool marked = false;
  for (QLabel* l : in.findChildren<QLabel*>())
    if (l->text().contains("(mixed)") && l->text().contains("Seed")) marked = true;
  EXPECT_TRUE(marked) << "the seed row says its values differ";
  // An edit from the inspector's own widget sets both, as one undo step.
  ParamEditor* seed = in.editor("seed");
  ASSERT_NE(seed, nullptr);
  Q_EMIT seed->edited(ParamValue(std::int64_t(9)), false);
  EXPECT_EQ(w->model().graph().node("a").params.getInt("seed"), 9);
  EXPECT_EQ(w->model().graph().node("b").params.getInt("seed"), 9);
  EXPECT_FALSE(in.mixed("seed"));
  EXPECT_EQ(w->model().undoStack().undoText(), "Set seed on 2 nodes");
  w->model().undoStack().undo();
  EXPECT_EQ(w->model().graph().node("a").params.getInt("seed"), 1);
  EXPECT_EQ(w->model().graph().node("b").params.getInt("seed"), 2);
  EXPECT_TRUE(in.mixed("seed"));
  // Different types: nothing to edit together, and the inspector says why.
  w->scene().selectNodes({"a", "c"});
  EXPECT_TRUE(in.nodes().empty());
  bool said = false;
  for (QLabel* l : in.findChildren<QLabel*>())
    if (l->text().contains("mixes Flatten, VirtualMold")) said = true;
  EXPECT_TRUE(said);
}
