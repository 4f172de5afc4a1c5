// Files a graph reads, in the editor: a missing one is marked on its node as
// the graph opens (before any cook), and Save As into another folder rewrites
// relative input paths so the copy still names the same files; the dialog
// opens in the graph's folder.
#include <gtest/gtest.h>

#include "EditorModel.h"
#include "EditorTestSupport.h"
#include "GraphScene.h"
#include "NodeItem.h"
#include "graph_runtime/FileReferences.h"
#include "graph_runtime/GraphFile.h"
#include "io/ImageFile.h"

#include <cstdlib>

using namespace skg;
using namespace skg::test;
namespace fs = std::filesystem;

namespace {

// A graph in `folder` with two LoadImage nodes reading the given paths.
fs::path graphReading(const fs::path& folder, const std::string& present, const std::string& absent) {
  Graph g(editorRegistry());
  g.addNode("LoadImage", "present");
  g.setParamJson("present", "path", present);
  g.addNode("LoadImage", "absent");
  g.setParamJson("absent", "path", absent);
  g.setUi("present", {{"x", 0}, {"y", 0}});
  g.setUi("absent", {{"x", 250}, {"y", 0}});
  const fs::path file = folder / "graph.json";
  saveGraph(g, file);
  return file;
}

}  // namespace

TEST(EditorFileReferences, AMissingInputFileIsMarkedOnItsNodeAsTheGraphOpens) {
  TempDir dir;
  fs::create_directories(dir / "tex");
  writeBytes(dir / "tex" / "albedo.png", "x");
  auto w = openWindow(graphReading(dir.path(), "tex/albedo.png", "tex/missing.png"));
  // No cook has run yet: the mark comes from the files alone.
  const QString problem = w->scene().nodeItem("absent")->fileProblem();
  EXPECT_TRUE(problem.contains("file not found")) << problem.toStdString();
  EXPECT_TRUE(problem.contains(QString::fromStdString((dir / "tex" / "missing.png").string()))) << "the whole path, resolved";
  EXPECT_TRUE(w->scene().nodeItem("absent")->toolTip().contains("file not found"));
  EXPECT_TRUE(w->scene().nodeItem("present")->fileProblem().isEmpty());
  // Pointing the node at a file that is there clears the mark at once.
  w->model().setParam("absent", "path", ParamValue(std::string("tex/albedo.png")));
  EXPECT_TRUE(w->scene().nodeItem("absent")->fileProblem().isEmpty());
  w->model().undoStack().undo();
  EXPECT_FALSE(w->scene().nodeItem("absent")->fileProblem().isEmpty()) << "and undo brings it back";
}

TEST(EditorFileReferences, SaveAsIntoAnotherFolderRewritesRelativeInputsToTheSameFiles) {
  TempDir dir;
  fs::create_directories(dir / "a" / "tex");
  fs::create_directories(dir / "b" / "c");
  writeBytes(dir / "a" / "tex" / "albedo.png", "x");
  auto w = openWindow(graphReading(dir / "a", "tex/albedo.png", "tex/albedo.png"));
  EXPECT_EQ(w->saveDialogStart(), dir / "a" / "graph.json") << "the dialog opens in the graph's folder";
  ASSERT_TRUE(w->saveTo(dir / "b" / "c" / "copy.json"));
  EXPECT_TRUE(w->lastMessage().contains("2 input path(s) rewritten")) << w->lastMessage().toStdString();
  const Graph copy = loadGraph(dir / "b" / "c" / "copy.json", editorRegistry());
  EXPECT_EQ(copy.node("present").params.getString("path"), "../../a/tex/albedo.png");
  EXPECT_TRUE(missingInputFiles(copy).empty()) << "the copy reads the same files";
  EXPECT_TRUE(w->scene().nodeItem("present")->fileProblem().isEmpty()) << "and the open document is not marked";
  EXPECT_FALSE(w->model().isModified());
  // Saving again in place rewrites nothing.
  ASSERT_TRUE(w->saveTo(dir / "b" / "c" / "copy.json"));
  EXPECT_FALSE(w->lastMessage().contains("rewritten"));
}

TEST(EditorFileReferences, ACopySavedElsewhereCooksWithSkingraphCook) {
  // A real image read through a relative path and written by a sink: the
  // copy saved into another folder cooks with exit 0 and writes its output.
  TempDir dir;
  fs::create_directories(dir / "a" / "tex");
  fs::create_directories(dir / "b");
  writeImageFile(dir / "a" / "tex" / "albedo.png", cv::Mat(8, 8, CV_32FC3, cv::Scalar(0.2, 0.4, 0.6)), ImageWriteOptions{});
  Graph g(editorRegistry());
  g.addNode("LoadImage", "albedo");
  g.setParamJson("albedo", "path", "tex/albedo.png");
  g.addNode("SaveImage", "save");
  g.setParamJson("save", "path", "albedo_copy.png");
  g.connect("albedo", "image", "save", "image");
  saveGraph(g, dir / "a" / "graph.json");
  auto w = openWindow(dir / "a" / "graph.json");
  ASSERT_TRUE(w->saveTo(dir / "b" / "copy.json"));
  const std::string cmd = cookExecutable().string() + " '" + (dir / "b" / "copy.json").string() + "' --output-dir '" +
                          (dir / "out").string() + "' > '" + (dir / "cook.log").string() + "' 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << readText(dir / "cook.log");
  EXPECT_TRUE(fs::exists(dir / "out" / "albedo_copy.png"));
}

TEST(EditorFileReferences, TheDialogForAShippedPresetOpensOutsideTheReadOnlyPresets) {
  auto w = openWindow(presets() / "regions" / "nose.json");
  ASSERT_TRUE(w->isReadOnly());
  const fs::path start = w->saveDialogStart();
  EXPECT_EQ(start.filename(), "nose.json");
  EXPECT_NE(start.parent_path(), presets() / "regions");
}
