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
