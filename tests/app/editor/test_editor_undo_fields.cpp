// Undo and redo from a focused inspector field: right after a value is set
// or typed, Ctrl+Z undoes the graph (not the field's text), Ctrl+Shift+Z
// redoes it, once per press, and the field shows the model's value.
#include <gtest/gtest.h>

#include <QDoubleSpinBox>
#include <QLineEdit>
#include <QTest>

#include "EditorModel.h"
#include "EditorTestSupport.h"
#include "GraphScene.h"
#include "Inspector.h"
#include "ParamEditors.h"

using namespace skg;
using namespace skg::test;

TEST(EditorUndo, CtrlZInAFocusedFieldUndoesTheGraphAndCtrlShiftZRedoes) {
  auto w = openWindow(fixtures() / "editor_small.json");
  w->activateWindow();
  w->scene().selectNodes({"render"});
  ASSERT_EQ(w->inspector().node(), "render");
  auto* field = w->inspector().editor("diffuse_scale")->findChild<QDoubleSpinBox*>("field");
  ASSERT_NE(field, nullptr);
  field->setFocus();
  ASSERT_TRUE(waitFor([&] { return field->hasFocus(); }, 5));
  auto value = [&] { return w->model().graph().node("render").params.getFloat("diffuse_scale"); };

  // Typed as an artist types: select the text, a new number, Enter.
  field->selectAll();
  QTest::keyClicks(field, "2.5");
  QTest::keyClick(field, Qt::Key_Return);
  ASSERT_DOUBLE_EQ(value(), 2.5);
  const int steps = w->model().undoStack().index();

  QTest::keyClick(field, Qt::Key_Z, Qt::ControlModifier);
  EXPECT_DOUBLE_EQ(value(), 1.0) << "the graph's undo, not the field's";
  EXPECT_EQ(w->model().undoStack().index(), steps - 1) << "exactly one step";
  EXPECT_DOUBLE_EQ(w->inspector().editor("diffuse_scale")->findChild<QDoubleSpinBox*>("field")->value(), 1.0) << "the field follows";
  QTest::keyClick(QApplication::focusWidget() ? QApplication::focusWidget() : field, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
  EXPECT_DOUBLE_EQ(value(), 2.5) << "redo from the field";
  EXPECT_EQ(w->model().undoStack().index(), steps);
}
