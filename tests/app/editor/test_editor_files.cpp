// The editor's document handling: prompts, atomic saves, autosave and
// recovery, and the --screenshot command.
#include <gtest/gtest.h>

#include <csignal>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <QMessageBox>

#include "Document.h"
#include "EditorApp.h"
#include "EditorModel.h"
#include "EditorTestSupport.h"
#include "graph_runtime/GraphFile.h"
#include "support/KillTrials.h"
#include <nlohmann/json.hpp>

using namespace skg;
using namespace skg::test;

namespace {
std::filesystem::path smallGraph() { return fixtures() / "editor_small.json"; }

// A copy of the small graph in `dir`, as a document an artist has open.
std::filesystem::path workingCopy(const TempDir& dir) {
  const auto doc = dir / "work.json";
  std::filesystem::copy_file(smallGraph(), doc);
  return doc;
}

// Points autosaves at a fresh folder for one test.
struct AutosaveFolder {
  TempDir dir;
  AutosaveFolder() { setenv("SKINGRAPH_AUTOSAVE_DIR", dir.path().c_str(), 1); }
  ~AutosaveFolder() { unsetenv("SKINGRAPH_AUTOSAVE_DIR"); }
};
}  // namespace

TEST(EditorFiles, ClosingWithUnsavedChangesPromptsAndCancelKeepsTheWindow) {
  AutosaveFolder autosave;
  auto w = openWindow(smallGraph());
  ASSERT_EQ(w->model().setParam("render", "exposure", ParamValue(4.0)), "");
  ASSERT_TRUE(w->model().isModified());
  QString text;
  answerNextMessageBox(QMessageBox::Cancel, &text);
  EXPECT_FALSE(w->close());
  EXPECT_TRUE(text.contains("unsaved")) << text.toStdString();
  EXPECT_TRUE(w->isVisible());
  answerNextMessageBox(QMessageBox::Discard, &text);
  EXPECT_TRUE(w->close());
}

TEST(EditorFiles, SaveWritesTheGraphAndClearsTheModifiedMark) {
  AutosaveFolder autosave;
  TempDir dir;
  auto w = openWindow(smallGraph());
  w->model().setParam("render", "exposure", ParamValue(4.0));
  ASSERT_TRUE(w->saveTo(dir / "saved.json"));
  EXPECT_FALSE(w->model().isModified());
  const Graph back = loadGraph(dir / "saved.json", editorRegistry());
  EXPECT_DOUBLE_EQ(back.node("render").params.getFloat("exposure"), 4.0);
  EXPECT_EQ(back.nodes().size(), w->model().graph().nodes().size());
  // A failed save says why and keeps the document modified.
  w->model().setParam("render", "exposure", ParamValue(5.0));
  QString text;
  answerNextMessageBox(QMessageBox::Ok, &text);
  EXPECT_FALSE(w->saveTo("/proc/definitely/not/writable.json"));
  EXPECT_TRUE(w->model().isModified());
  EXPECT_TRUE(text.contains("writable.json")) << text.toStdString();
}

TEST(EditorFiles, AShippedPresetOpensReadOnlyAndSaveAsksForANewFile) {
  AutosaveFolder autosave;
  TempDir dir;
  const auto shipped = presets() / "regions" / "nose.json";
  const std::string before = readText(shipped);
  auto w = openWindow(shipped);
  EXPECT_TRUE(w->isReadOnly());
  EXPECT_TRUE(w->windowTitle().contains("read-only")) << w->windowTitle().toStdString();
  int asked = 0;
  w->setSavePathChooser([&] {
    ++asked;
    return dir / "my_nose.json";
  });
  w->model().setParam("grow", "seed", ParamValue(99));
  ASSERT_TRUE(w->save());
  EXPECT_EQ(asked, 1) << "Save asks for a new file";
  EXPECT_EQ(readText(shipped), before) << "the shipped preset is untouched";
  EXPECT_EQ(loadGraph(dir / "my_nose.json", editorRegistry()).node("grow").params.getInt("seed"), 99);
  EXPECT_EQ(w->model().path(), dir / "my_nose.json");
  EXPECT_FALSE(w->isReadOnly()) << "the copy is the document now";
  EXPECT_FALSE(w->windowTitle().contains("read-only"));
  w->model().setParam("grow", "seed", ParamValue(100));
  ASSERT_TRUE(w->save());
  EXPECT_EQ(asked, 1) << "the copy saves in place";

  // Saving onto a shipped file by name is refused, with the reason.
  QString text;
  answerNextMessageBox(QMessageBox::Ok, &text);
  EXPECT_FALSE(w->saveTo(shipped));
  EXPECT_TRUE(text.contains("read-only")) << text.toStdString();
  EXPECT_EQ(readText(shipped), before);

  // Cancelling the question saves nothing and keeps the edit.
  ASSERT_TRUE(w->openFile(shipped));
  w->model().setParam("grow", "seed", ParamValue(7));
  w->setSavePathChooser([] { return std::filesystem::path(); });
  EXPECT_FALSE(w->save());
  EXPECT_TRUE(w->model().isModified());
  EXPECT_EQ(readText(shipped), before);
}

namespace {
// A graph large enough that each save takes long enough to be killed in it.
Graph bigGraph() {
  Graph big(editorRegistry());
  for (int i = 0; i < 3000; ++i) big.addNode("Flatten", "flat" + std::to_string(i));
  return big;
}
}  // namespace

TEST(EditorFiles, AKillDuringSaveLeavesThePreviousFileIntact) {
  TempDir dir;
  const auto path = dir / "graph.json";
  const Graph big = bigGraph();
  const Graph small = loadGraph(smallGraph(), editorRegistry());
  saveDocument(small, path);
  const KillTrialCounts counts = runKillTrials(
      20, dir.path(), [&]() -> std::function<void()> { return [&] { saveDocument(big, path); }; },  // the editor's save path
      [&](int trial) {
        // Whatever the moment, the file is a whole graph: the old one or the new one.
        Graph g(editorRegistry());
        ASSERT_NO_THROW(g = loadGraph(path, editorRegistry())) << "trial " << trial;
        EXPECT_TRUE(g.nodes().size() == small.nodes().size() || g.nodes().size() == big.nodes().size());
        saveDocument(small, path);
      });
  EXPECT_GE(counts.killedMidWrite, 5) << "the kills must land in saves for this test to mean anything";
  EXPECT_EQ(counts.leftAfterSweep, 0);
  std::cout << counts.killedMidWrite << " of " << counts.trials << " kills landed mid-save\n";
  // The next editor session's save removes what the killed ones left (their
  // processes are gone); nothing but the graph remains.
  const pid_t next = fork();
  ASSERT_GE(next, 0);
  if (next == 0) {
    saveDocument(small, path);
    _exit(0);
  }
  waitpid(next, nullptr, 0);
  std::vector<std::string> left;
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    if (e.path().filename() != "graph.json") left.push_back(e.path().filename().string());
  EXPECT_TRUE(left.empty()) << left.size() << " left, e.g. " << left.front();
}

TEST(EditorFiles, AKillDuringAutosaveLeavesARecoverableGraph) {
  AutosaveFolder autosave;
  TempDir dir;
  const auto doc = workingCopy(dir);
  const auto file = autosavePathFor(doc, "w1");
  const Graph big = bigGraph();
  const Graph small = loadGraph(smallGraph(), editorRegistry());
  writeAutosave(small, doc, file);
  releaseAutosave(file);
  const KillTrialCounts counts = runKillTrials(
      20, file.parent_path(), [&]() -> std::function<void()> { return [&] { writeAutosave(big, doc, file); }; },
      [&](int trial) {
        // The editor that autosaved is gone: its autosave is offered, whole.
        const auto found = findRecoveries();
        ASSERT_EQ(found.size(), 1u) << "trial " << trial;
        EXPECT_EQ(std::filesystem::absolute(found[0].document), std::filesystem::absolute(doc));
        Graph g(editorRegistry());
        ASSERT_NO_THROW(g = loadGraph(file, editorRegistry())) << "trial " << trial;
        EXPECT_TRUE(g.nodes().size() == small.nodes().size() || g.nodes().size() == big.nodes().size());
        writeAutosave(small, doc, file);
        releaseAutosave(file);
      });
  EXPECT_GE(counts.killedMidWrite, 5) << "the kills must land in autosaves for this test to mean anything";
  EXPECT_EQ(counts.leftAfterSweep, 0);
  std::cout << counts.killedMidWrite << " of " << counts.trials << " kills landed mid-autosave\n";
}

TEST(EditorFiles, SavingThroughALinkKeepsTheLinkAndTheGraphKeepsItsMode) {
  AutosaveFolder autosave;
  TempDir dir;
  std::filesystem::create_directories(dir / "shared_library");
  const auto real = dir / "shared_library" / "look.json";
  std::filesystem::copy_file(smallGraph(), real);
  ASSERT_EQ(::chmod(real.c_str(), 0600), 0);
  std::filesystem::create_symlink(real, dir / "look.json");
  auto w = openWindow(dir / "look.json");
  ASSERT_EQ(w->model().setParam("render", "exposure", ParamValue(3.0)), "");
  ASSERT_TRUE(w->saveTo(dir / "look.json"));
  EXPECT_TRUE(std::filesystem::is_symlink(dir / "look.json")) << "the link stays a link";
  EXPECT_DOUBLE_EQ(loadGraph(real, editorRegistry()).node("render").params.getFloat("exposure"), 3.0) << "its target is saved";
  struct stat st {};
  ASSERT_EQ(::stat(real.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0600u) << "a private graph stays private";
  std::vector<std::string> left;
  for (const auto& e : std::filesystem::directory_iterator(dir / "shared_library"))
    if (e.path().filename() != "look.json") left.push_back(e.path().filename().string());
  EXPECT_TRUE(left.empty()) << "no temporary left beside the target";
}

TEST(EditorFiles, AutosaveRecoversTheGraphAfterACrash) {
  AutosaveFolder autosave;
  TempDir dir;
  const auto doc = workingCopy(dir);
  {
    auto w = openWindow(doc);
    ASSERT_EQ(w->model().setParam("grow", "seed", ParamValue(std::int64_t(77))), "");
    std::string id;
    w->model().addNode("Flatten", QPointF(0, 500), &id);
    w->autosaveNow();
    ASSERT_TRUE(std::filesystem::exists(w->autosaveFile()));
    // The window goes away without closing: as a crash would leave it.
  }
  const auto found = findRecoveries();
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(std::filesystem::absolute(found[0].document), std::filesystem::absolute(doc));
  auto w = openWindow({});
  ASSERT_TRUE(w->recover(found[0]));
  EXPECT_EQ(w->model().graph().node("grow").params.getInt("seed"), 77);
  EXPECT_TRUE(w->model().graph().hasNode("flatten1"));
  EXPECT_EQ(w->model().path(), doc);
  EXPECT_TRUE(w->model().isModified()) << "recovered work is not on disk yet";
  EXPECT_TRUE(findRecoveries().empty()) << "a recovered autosave is consumed";
  // A clean close leaves nothing to recover.
  ASSERT_TRUE(w->saveTo(doc));
  EXPECT_TRUE(w->close());
  EXPECT_TRUE(findRecoveries().empty());
}

namespace {
// Field 22 of /proc/PID/stat, as the owner lock records it.
std::string startTimeOf(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat;
  std::getline(in, stat);
  std::istringstream fields(stat.substr(stat.rfind(')') + 1));
  std::string f;
  for (int i = 3; i <= 22; ++i) fields >> f;
  return f;
}
}  // namespace

TEST(EditorFiles, AnAutosaveIsOfferedOnlyOnceTheEditorThatOwnsItIsGone) {
  AutosaveFolder autosave;
  TempDir dir;
  const auto doc = workingCopy(dir);
  auto w = openWindow(doc);
  ASSERT_EQ(w->model().setParam("grow", "seed", ParamValue(std::int64_t(5))), "");
  w->autosaveNow();
  const auto mine = w->autosaveFile();
  ASSERT_TRUE(std::filesystem::exists(mine));
  // A second editor starting now (findRecoveries is what it asks) neither offers nor removes live work.
  EXPECT_TRUE(findRecoveries().empty());
  EXPECT_TRUE(std::filesystem::exists(mine));

  // Work owned by another running process: not offered while it runs, offered once it is gone.
  const pid_t other = fork();
  if (other == 0) {
    execl("/bin/sleep", "sleep", "60", static_cast<char*>(nullptr));
    _exit(127);
  }
  ASSERT_GT(other, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // exec done: its start time is its own
  const auto theirs = autosaveDir() / "theirs-000000000000.autosave.json";
  std::filesystem::copy_file(mine, theirs);
  const nlohmann::json lock = {{"host", hostName()}, {"pid", other}, {"start", startTimeOf(other)}};
  std::ofstream(theirs.string() + ".owner") << lock.dump();
  EXPECT_TRUE(autosaveOwnerIsRunning(theirs));
  EXPECT_TRUE(findRecoveries().empty());
  kill(other, SIGKILL);
  waitpid(other, nullptr, 0);
  EXPECT_FALSE(autosaveOwnerIsRunning(theirs));
  auto found = findRecoveries();
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].autosaveFile, theirs);
  // A lock whose PID runs but is another process (a reused PID): the start time tells them apart.
  const nlohmann::json reused = {{"host", hostName()}, {"pid", static_cast<long>(getpid())}, {"start", "1"}};
  std::ofstream(theirs.string() + ".owner") << reused.dump();
  EXPECT_FALSE(autosaveOwnerIsRunning(theirs));
  discardAutosave(theirs);
  EXPECT_FALSE(std::filesystem::exists(theirs.string() + ".owner"));

  // This window going away without a clean close (as a crash leaves it) releases its autosave.
  w.reset();
  found = findRecoveries();
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].autosaveFile, mine);
}

TEST(EditorFiles, CommandLineIsParsedWithClearErrors) {
  const auto cl = parseEditorCommandLine({"g.json", "--screenshot", "s.png", "--timeout", "30", "--select", "grow"});
  EXPECT_EQ(cl.select, "grow");
  EXPECT_EQ(cl.graph, "g.json");
  EXPECT_EQ(cl.screenshot, "s.png");
  EXPECT_DOUBLE_EQ(cl.timeoutSeconds, 30);
  EXPECT_THROW(parseEditorCommandLine({"--screenshot"}), std::invalid_argument);
  EXPECT_THROW(parseEditorCommandLine({"--bogus"}), std::invalid_argument);
  EXPECT_THROW(parseEditorCommandLine({"--timeout", "soon"}), std::invalid_argument);
  EXPECT_THROW(parseEditorCommandLine({"a.json", "b.json"}), std::invalid_argument);
  EXPECT_TRUE(parseEditorCommandLine({"--version"}).version);
  const auto look = parseEditorCommandLine({"--lighting", "overcast", "--background", "environment"});
  EXPECT_EQ(look.lighting, "overcast");
  EXPECT_EQ(look.background, "environment");
  EXPECT_THROW(parseEditorCommandLine({"--lighting", "sunset"}), std::invalid_argument);  // no such preset or file
  EXPECT_THROW(parseEditorCommandLine({"--background", "black"}), std::invalid_argument);
}

TEST(EditorFiles, VersionIsPrintedWithoutADisplay) {
  // No X server to connect to: a QApplication on xcb would abort, so this
  // also shows that --version starts none.
  const auto r = runCommand("env -u DISPLAY -u WAYLAND_DISPLAY QT_QPA_PLATFORM=xcb " + std::string(SKINGRAPH_EDITOR_EXE) + " --version");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(r.output.rfind("skingraph 0.", 0), 0u) << r.output;
}

TEST(EditorFiles, ScreenshotCommandCooksAndSavesTheWholeWindow) {
  TempDir dir;
  const auto shot = dir / "window.png";
  const auto r = runCommand(std::string(SKINGRAPH_EDITOR_EXE) + " " + smallGraph().string() + " --screenshot " +
                            shot.string() + " --timeout 120");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  QImage img(QString::fromStdString(shot.string()));
  ASSERT_FALSE(img.isNull());
  EXPECT_GE(img.width(), 1200);
  EXPECT_GE(img.height(), 700);
  // A missing graph fails with the file named.
  const auto bad = runCommand(std::string(SKINGRAPH_EDITOR_EXE) + " /nonexistent/graph.json --screenshot " +
                              (dir / "x.png").string() + " --timeout 20");
  EXPECT_NE(bad.exitCode, 0);
}

TEST(EditorFiles, ScreenshotOfAFailingGraphNamesTheNodeAndATimeoutStillWritesThePicture) {
  TempDir dir;
  // A LoadImage of a file that is not there: the node fails when its thumbnail cooks.
  writeBytes(dir / "broken.json", R"({"format": "skingraph", "version": 2, "nodes": [
    {"id": "albedo_in", "type": "LoadImage", "params": {"path": "no/such/albedo.png"}, "ui": {"x": 0, "y": 0}}], "links": []})");
  const auto shot = dir / "broken.png";
  const auto r = runCommand(std::string(SKINGRAPH_EDITOR_EXE) + " " + (dir / "broken.json").string() + " --screenshot " + shot.string() +
                            " --timeout 120 2>&1");
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_NE(r.output.find("node 'albedo_in' failed"), std::string::npos) << r.output;
  EXPECT_FALSE(QImage(QString::fromStdString(shot.string())).isNull()) << "the picture shows the failure";
  // Too short a timeout: exit 3, and the unfinished window is still written.
  const auto late = dir / "late.png";
  const auto t = runCommand(std::string(SKINGRAPH_EDITOR_EXE) + " " + smallGraph().string() + " --screenshot " + late.string() +
                            " --timeout 0.01 2>&1");
  EXPECT_EQ(t.exitCode, 3) << t.output;
  EXPECT_NE(t.output.find("did not finish cooking"), std::string::npos) << t.output;
  EXPECT_FALSE(QImage(QString::fromStdString(late.string())).isNull());
  // An environment file that is not an image: exit 1 naming it (the picture has the graph's lights).
  writeBytes(dir / "sky.exr", "not an EXR");
  const auto sky = runCommand(std::string(SKINGRAPH_EDITOR_EXE) + " " + smallGraph().string() + " --lighting " + (dir / "sky.exr").string() +
                              " --screenshot " + (dir / "sky.png").string() + " --timeout 120 2>&1");
  EXPECT_EQ(sky.exitCode, 1) << sky.output;
  EXPECT_NE(sky.output.find("--lighting: environment " + (dir / "sky.exr").string()), std::string::npos) << sky.output;
  // A --compare output that is not there: exit 2 naming it, as a bad --select.
  const auto cmp = runCommand(std::string(SKINGRAPH_EDITOR_EXE) + " " + smallGraph().string() + " --compare nowhere.normals --screenshot " +
                              (dir / "cmp.png").string() + " --timeout 120 2>&1");
  EXPECT_EQ(cmp.exitCode, 2) << cmp.output;
  EXPECT_NE(cmp.output.find("--compare: no output 'nowhere.normals'"), std::string::npos) << cmp.output;
}
