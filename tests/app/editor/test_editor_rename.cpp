// Renaming a node in the editor: F2 in the graph view asks for the new id,
// links follow, one undo step puts it back, a taken id is refused with the
// reason, and the saved graph takes `skingraph-cook --set NEWID.PARAM`.
#include <gtest/gtest.h>

#include <QTest>

#include "EditorModel.h"
#include "EditorTestSupport.h"
#include "GraphScene.h"
#include "GraphView.h"
#include "NodeItem.h"
#include "graph_runtime/GraphFile.h"

using namespace skg;
using namespace skg::test;

TEST(EditorRename, F2RenamesTheSelectedNodeLinksFollowAndUndoRestoresIt) {
  TempDir dir;
  auto w = openWindow(fixtures() / "editor_small.json");
  const std::size_t links = w->model().graph().links().size();
  w->scene().selectNodes({"mold"});
  QString asked;
  w->setRenameChooser([&](const QString& current) {
    asked = current;
    return QString("mold_forehead");
  });
  w->view().setFocus();
  QTest::keyClick(&w->view(), Qt::Key_F2);
  EXPECT_EQ(asked, "mold") << "asked with the current id";
  ASSERT_TRUE(w->model().graph().hasNode("mold_forehead"));
  EXPECT_FALSE(w->model().graph().hasNode("mold"));
  EXPECT_NE(w->scene().nodeItem("mold_forehead"), nullptr);
  EXPECT_EQ(w->scene().selectedNodes(), std::set<std::string>{"mold_forehead"});
  EXPECT_EQ(w->model().graph().links().size(), links) << "every link follows";
  EXPECT_TRUE(w->lastMessage().contains("Renamed mold to mold_forehead")) << w->lastMessage().toStdString();

  // The saved graph cooks with --set on the new id.
  ASSERT_TRUE(w->saveTo(dir / "renamed.json"));
  const CommandResult cook = runCommand(cookExecutable().string() + " '" + (dir / "renamed.json").string() +
                                        "' --only mold_forehead --set mold_forehead.seed=5 --output-dir '" + (dir / "out").string() + "' 2>&1");
  EXPECT_EQ(cook.exitCode, 0) << cook.output;

  w->model().undoStack().undo();
  EXPECT_TRUE(w->model().graph().hasNode("mold"));
  EXPECT_FALSE(w->model().graph().hasNode("mold_forehead"));
  EXPECT_EQ(w->model().graph().links().size(), links);

  // A taken id is refused, with the reason, and nothing changes.
  w->scene().selectNodes({"mold"});
  w->setRenameChooser([](const QString&) { return QString("ps"); });
  QTest::keyClick(&w->view(), Qt::Key_F2);
  EXPECT_TRUE(w->model().graph().hasNode("mold"));
  EXPECT_TRUE(w->lastMessage().contains("already exists")) << w->lastMessage().toStdString();
}
