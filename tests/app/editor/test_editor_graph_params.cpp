// Graph parameters: right-click > Expose in the inspector (here through its
// chooser) adds a named knob on every selected node's parameter, one undo
// step; the Graph Parameters panel edits all its targets at once, follows
// the inspector and undo, and Unexposes; refusals say why; the default graph
// exposes its main knobs.
#include <gtest/gtest.h>

#include <QToolButton>

#include "EditorModel.h"
#include "EditorTestSupport.h"
#include "GraphParamsPanel.h"
#include "GraphScene.h"
#include "Inspector.h"
#include "ParamEditors.h"
#include "graph_runtime/GraphFile.h"
#include "graph_runtime/Preset.h"

using namespace skg;
using namespace skg::test;

TEST(EditorGraphParams, ExposeEditFromThePanelAndUnexposeEachOneUndoStep) {
  TempDir dir;
  writeBytes(dir / "two.json", R"({"format": "skingraph", "version": 2, "nodes": [
    {"id": "a", "type": "VirtualMold", "params": {"size": 64, "seed": 1}, "ui": {"x": 0, "y": 0}},
    {"id": "b", "type": "VirtualMold", "params": {"size": 64, "seed": 2}, "ui": {"x": 0, "y": 200}}], "links": []})");
  auto w = openWindow(dir / "two.json");
  GraphParamsPanel& panel = w->graphParams();
  EXPECT_EQ(panel.rowCount(), 0);
  w->scene().selectNodes({"a", "b"});
  ExposedParam proposed;
  w->inspector().setExposeChooser([&](const ExposedParam& p) {
    proposed = p;
    ExposedParam chosen = p;
    chosen.name = "mold_seed";
    chosen.label = "Mold seed";
    return std::optional<ExposedParam>(chosen);
  });
  w->inspector().expose("seed");
  EXPECT_EQ(proposed.name, "seed");
  EXPECT_EQ(proposed.label, "Seed");
  const PresetInfo info = presetInfo(w->model().graph(), "t");
  ASSERT_EQ(info.exposed.size(), 1u);
  EXPECT_EQ(info.exposed[0].name, "mold_seed");
  EXPECT_EQ(info.exposed[0].targets, (std::vector<std::pair<std::string, std::string>>{{"a", "seed"}, {"b", "seed"}}));
  EXPECT_EQ(w->model().undoStack().undoText(), "Expose mold_seed");
  ASSERT_EQ(panel.rowCount(), 1);
  EXPECT_TRUE(w->lastMessage().contains("--set mold_seed=VALUE")) << w->lastMessage().toStdString();

  // The panel's editor sets every target, as one step.
  Q_EMIT panel.editor("mold_seed")->edited(ParamValue(std::int64_t(40)), false);
  EXPECT_EQ(w->model().graph().node("a").params.getInt("seed"), 40);
  EXPECT_EQ(w->model().graph().node("b").params.getInt("seed"), 40);
  EXPECT_EQ(w->model().undoStack().undoText(), "Set seed on 2 nodes");
  w->model().undoStack().undo();
  EXPECT_EQ(w->model().graph().node("b").params.getInt("seed"), 2);

  // The same parameter again (under the proposed name): refused, with the reason.
  w->inspector().setExposeChooser([](const ExposedParam& p) { return std::optional<ExposedParam>(p); });
  w->inspector().expose("seed");
  EXPECT_TRUE(w->lastMessage().contains("already exposed as 'mold_seed'")) << w->lastMessage().toStdString();
  EXPECT_EQ(panel.rowCount(), 1);

  // Unexpose from the panel; undo brings it back.
  auto* remove = panel.findChild<QToolButton*>("unexpose_mold_seed");
  ASSERT_NE(remove, nullptr);
  remove->click();
  EXPECT_EQ(panel.rowCount(), 0);
  EXPECT_FALSE(w->model().graph().metadata.contains("exposed"));
  w->model().undoStack().undo();
  EXPECT_EQ(panel.rowCount(), 1);

  // Deleting a target drops it from the list (the saved graph still loads and cooks); undo restores both.
  w->model().removeNodes({"b"});
  PresetInfo left = presetInfo(w->model().graph(), "t");
  ASSERT_EQ(left.exposed.size(), 1u);
  EXPECT_EQ(left.exposed[0].targets.size(), 1u);
  w->model().removeNodes({"a"});
  EXPECT_EQ(panel.rowCount(), 0);
  ASSERT_TRUE(w->saveTo(dir / "pruned.json"));
  NodeRegistry registry;
  registerBuiltinNodes(registry);
  EXPECT_NO_THROW(presetInfo(loadGraph(dir / "pruned.json", registry), "pruned.json"));
  w->model().undoStack().undo();
  w->model().undoStack().undo();
  EXPECT_EQ(presetInfo(w->model().graph(), "t").exposed[0].targets.size(), 2u);
  EXPECT_EQ(panel.rowCount(), 1);
}

TEST(EditorGraphParams, TheDefaultGraphExposesItsMainKnobs) {
  NodeRegistry registry;
  registerBuiltinNodes(registry);
  const Graph g = loadGraph(presets() / "full_face.json", registry);
  const PresetInfo info = presetInfo(g, "full_face.json");
  std::set<std::string> names;
  for (const ExposedParam& e : info.exposed) names.insert(e.name);
  for (const char* knob : {"forehead_pore_scale", "nose_pore_scale", "cheek_pore_scale", "chin_pore_scale", "forehead_seed",
                           "curve_seed", "face_width", "face_height", "head_albedo_width", "light_position", "light_intensity"})
    EXPECT_TRUE(names.count(knob)) << knob;
  for (const ExposedParam& e : info.exposed) EXPECT_FALSE(e.label.empty()) << e.name;
}
