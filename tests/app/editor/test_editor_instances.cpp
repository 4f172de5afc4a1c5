// Graph instances in the editor (actions/InstanceActions.h): Insert Preset
// places one node whose ports are the preset's named outputs and whose
// inspector rows are its exposed parameters; an edit of one recomputes only
// that instance; a preset changed on disk is offered as an update (one undo
// step); double-click opens the inside; Save As elsewhere rewrites the paths
// inside an instance, and the copy cooks.
#include <gtest/gtest.h>

#include <cstdlib>

#include "CookScheduler.h"
#include "EditorModel.h"
#include "EditorTestSupport.h"
#include "GraphScene.h"
#include "Inspector.h"
#include "NodeItem.h"
#include "ParamEditors.h"
#include "actions/InstanceActions.h"
#include "graph_runtime/GraphFile.h"
#include "graph_runtime/GraphInstance.h"

using namespace skg;
using namespace skg::test;
namespace fs = std::filesystem;

namespace {

const char* kEmptyGraph = R"({"format": "skingraph", "version": 3, "nodes": [], "links": []})";

// SKINGRAPH_PRESET_PATH for one test: a studio folder searched before the shipped presets.
struct StudioPresets {
  explicit StudioPresets(const fs::path& dir) { ::setenv("SKINGRAPH_PRESET_PATH", dir.c_str(), 1); }
  ~StudioPresets() { ::unsetenv("SKINGRAPH_PRESET_PATH"); }
};

void makeSmall(MainWindow& w, const std::string& id) {
  w.model().setParam(id, "width", ParamValue(std::int64_t(64)));
  w.model().setParam(id, "height", ParamValue(std::int64_t(64)));
}

}  // namespace

TEST(EditorInstances, APresetIsOneNodeWithItsExposedParametersAndAnEditRecomputesOnlyThatInstance) {
  TempDir dir;
  writeBytes(dir / "host.json", kEmptyGraph);
  auto w = openWindow(dir / "host.json");
  w->insertPreset(presets() / "regions" / "nose.json");
  w->insertPreset(presets() / "regions" / "chin.json");
  const Graph& g = w->model().graph();
  ASSERT_EQ(g.nodes().size(), 2u) << w->lastMessage().toStdString();
  ASSERT_TRUE(g.hasNode("nose1") && g.hasNode("chin1"));
  const GraphNode& nose = g.node("nose1");
  ASSERT_TRUE(nose.instance);
  ASSERT_EQ(nose.type->outputs.size(), 1u);
  EXPECT_EQ(nose.type->outputs[0].name, "normals");
  EXPECT_EQ(nose.type->outputs[0].type, ValueType::NormalMap);
  NodeItem* item = w->scene().nodeItem("nose1");
  ASSERT_TRUE(item && item->isInstance());
  ASSERT_TRUE(item->output("normals"));
  EXPECT_EQ(w->model().undoStack().undoText(), "Insert preset chin");

  w->scene().selectNodes({"nose1"});
  for (const char* p : {"pore_scale", "seed", "width", "height", "curvature"}) EXPECT_TRUE(w->inspector().editor(p)) << p;
  EXPECT_FALSE(w->inspector().editor("scale")) << "the inner nodes' other parameters stay inside";
  const ParamSpec& pore = *nose.type->findParam("pore_scale");
  EXPECT_EQ(*pore.min, 0.5);
  EXPECT_EQ(*pore.max, 2.0);
  EXPECT_NE(pore.doc.find("size of pores"), std::string::npos);

  makeSmall(*w, "nose1");
  makeSmall(*w, "chin1");
  ASSERT_TRUE(waitCooked(*w, 60));
  ASSERT_EQ(w->scheduler().status("nose1").state, NodeState::Clean) << w->scheduler().status("nose1").message;
  ASSERT_EQ(w->scheduler().status("chin1").state, NodeState::Clean) << w->scheduler().status("chin1").message;
  EXPECT_TRUE(w->scene().nodeItem("nose1")->hasThumbnail());

  const int before = w->scheduler().computedTotal();
  const NodeStatus chinBefore = w->scheduler().status("chin1/grow");
  const Hash128 was = w->scheduler().status("nose1/grow").hash;
  Q_EMIT w->inspector().editor("pore_scale")->edited(ParamValue(1.4), false);
  EXPECT_EQ(g.node("nose1").params.getFloat("pore_scale"), 1.4);
  ASSERT_TRUE(waitFor([&] { return w->scheduler().status("nose1/grow").hash != was; }, 30));
  ASSERT_TRUE(waitCooked(*w, 60));
  EXPECT_EQ(w->scheduler().status("nose1/mold").source, ResultSource::Computed) << "pore_scale drives the mold";
  EXPECT_EQ(w->scheduler().status("chin1/grow").hash, chinBefore.hash) << "the other instance is not recomputed";
  const int ran = w->scheduler().computedTotal() - before;
  EXPECT_GT(ran, 0);
  EXPECT_LE(ran, 10) << "the edited instance's four kernels and its boundary, as a proxy and at full size";
  w->model().undoStack().undo();
  EXPECT_EQ(g.node("nose1").params.getFloat("pore_scale"), 1.0);
}

TEST(EditorInstances, AChangedPresetIsOfferedAsAnUpdateThatKeepsTheValuesAndIsOneUndoStep) {
  TempDir studio, dir;
  const StudioPresets path(studio.path());
  nlohmann::json preset = nlohmann::json::parse(readText(presets() / "regions" / "nose.json"));
  writeBytes(studio / "nose.json", preset.dump(2));
  writeBytes(dir / "host.json", kEmptyGraph);
  auto w = openWindow(dir / "host.json");
  w->insertPreset(studio / "nose.json");
  ASSERT_TRUE(w->model().graph().hasNode("nose1")) << w->lastMessage().toStdString();
  makeSmall(*w, "nose1");
  w->refreshInstances();
  EXPECT_FALSE(w->instances().updateFor("nose1"));
  EXPECT_FALSE(w->scene().nodeItem("nose1")->updateAvailable());

  // The studio's preset moves on: revision 2 curves the mold further by default.
  preset["metadata"]["revision"] = 2;
  for (auto& n : preset["nodes"])
    if (n["id"] == "mold") n["params"]["curvature_deg"] = 31.0;
  writeBytes(studio / "nose.json", preset.dump(2));
  w->refreshInstances();
  const auto update = w->instances().updateFor("nose1");
  ASSERT_TRUE(update);
  EXPECT_EQ(update->revision, 2);
  EXPECT_TRUE(w->scene().nodeItem("nose1")->updateAvailable());
  EXPECT_TRUE(w->lastMessage().contains("changed preset")) << w->lastMessage().toStdString();

  const int steps = w->model().undoStack().count();
  const QString said = w->instances().update("nose1");
  EXPECT_TRUE(said.contains("revision 1 to 2")) << said.toStdString();
  const GraphNode& n = w->model().graph().node("nose1");
  EXPECT_EQ(n.instance->revision, 2);
  EXPECT_EQ(n.params.getInt("width"), 64) << "values set on the instance are kept";
  EXPECT_EQ(n.params.getFloat("curvature"), 31.0) << "a value left at the preset's default follows the preset";
  EXPECT_EQ(w->model().undoStack().count(), steps + 1);
  EXPECT_FALSE(w->instances().updateFor("nose1"));
  ASSERT_TRUE(waitFor([&] { return !w->scene().nodeItem("nose1")->updateAvailable(); }, 5));
  w->model().undoStack().undo();
  EXPECT_EQ(w->model().graph().node("nose1").instance->revision, 1);
  EXPECT_EQ(w->model().graph().node("nose1").params.getInt("width"), 64);

  // Double-click opens the preset itself, to edit it.
  MainWindow* inside = w->openInstance("nose1");
  ASSERT_TRUE(inside);
  EXPECT_EQ(inside->model().path(), studio / "nose.json");
  EXPECT_TRUE(inside->model().graph().hasNode("grow"));
  inside->close();
}

TEST(EditorInstances, WithoutItsPresetOnThePathDoubleClickOpensACopyOfTheContents) {
  TempDir dir;
  const fs::path custom = dir / "custom_skin.json";
  writeBytes(custom, readText(presets() / "regions" / "chin.json"));
  writeBytes(dir / "host.json", kEmptyGraph);
  auto w = openWindow(dir / "host.json");
  w->insertPreset(custom);
  ASSERT_TRUE(w->model().graph().hasNode("custom_skin1")) << w->lastMessage().toStdString();
  MainWindow* inside = w->openInstance("custom_skin1");
  ASSERT_TRUE(inside);
  EXPECT_TRUE(inside->model().path().empty()) << "a copy, saved wherever the artist chooses";
  EXPECT_EQ(inside->model().graph().nodes().size(), w->model().graph().node("custom_skin1").instance->contents.nodes().size());
  EXPECT_EQ(w->openInstance("missing"), nullptr);
  inside->close();
}

TEST(EditorInstances, SaveAsElsewhereRewritesThePathsInsideAnInstanceAndTheCopyCooks) {
  TempDir dir;
  fs::create_directories(dir / "a");
  fs::create_directories(dir / "b" / "deeper");
  writeBytes(dir / "a" / "host.json", kEmptyGraph);
  auto w = openWindow(dir / "a" / "host.json");
  w->insertPreset(presets() / "capture.json");
  ASSERT_TRUE(w->model().graph().hasNode("capture1")) << w->lastMessage().toStdString();
  std::string save;
  ASSERT_EQ(w->model().addNode("SaveImage", QPointF(400, 0), &save), "");
  ASSERT_EQ(w->model().connectPorts("capture1", "normals", save, "image"), "");
  w->model().setParam(save, "path", ParamValue(std::string("normals.exr")));
  const auto photos = [&](const Graph& g) { return g.node("capture1").instance->contents.node("photos").params.getString("path"); };
  const fs::path shipped = fs::weakly_canonical(presets() / "examples" / "capture_nose");
  EXPECT_EQ(fs::weakly_canonical(dir / "a" / photos(w->model().graph())), shipped) << "placed: relative to the host's folder";
  ASSERT_TRUE(w->saveTo(dir / "a" / "host.json"));
  ASSERT_TRUE(w->saveTo(dir / "b" / "deeper" / "copy.json"));
  const Graph copy = loadGraph(dir / "b" / "deeper" / "copy.json", editorRegistry());
  EXPECT_EQ(fs::weakly_canonical(dir / "b" / "deeper" / photos(copy)), shipped) << photos(copy);
  const CommandResult cook = runCommand(cookExecutable().string() + " '" + (dir / "b" / "deeper" / "copy.json").string() +
                                        "' --output-dir '" + (dir / "out").string() + "'");
  EXPECT_EQ(cook.exitCode, 0) << cook.output;
  EXPECT_TRUE(fs::exists(dir / "out" / "normals.exr"));
}
