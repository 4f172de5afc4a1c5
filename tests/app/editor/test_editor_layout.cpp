// Auto-layout: the layered layout on known graphs (crossings removed, no
// overlaps, links left to right, deterministic), a graph without positions
// laid out as it opens, and L in the graph view as one undo step.
#include <gtest/gtest.h>

#include <QTest>
#include <random>

#include "AutoLayout.h"
#include "EditorModel.h"
#include "EditorTestSupport.h"
#include "GraphScene.h"
#include "GraphView.h"
#include "LinkItem.h"
#include "NodeItem.h"
#include "support/TestPaths.h"

using namespace skg;
using namespace skg::test;

namespace {

using Edges = std::vector<std::pair<std::string, std::string>>;

// No two boxes overlap, and every edge starts left of where it ends.
void expectTidy(const std::vector<LayoutBox>& boxes, const Edges& edges, const std::map<std::string, QPointF>& at) {
  std::map<std::string, QRectF> rect;
  for (const auto& b : boxes) rect[b.id] = QRectF(at.at(b.id), b.size);
  for (auto i = rect.begin(); i != rect.end(); ++i)
    for (auto j = std::next(i); j != rect.end(); ++j) EXPECT_FALSE(i->second.intersects(j->second)) << i->first << " overlaps " << j->first;
  for (const auto& [from, to] : edges) EXPECT_LT(rect[from].right(), rect[to].left()) << from << " -> " << to << " runs right to left";
}

}  // namespace

TEST(AutoLayout, CountsCrossingsOfAKnownOrder) {
  EXPECT_EQ(countCrossings({{0, 1}, {2, 3}}, {{0, 3}, {1, 2}}), 1);
  EXPECT_EQ(countCrossings({{0, 1}, {3, 2}}, {{0, 3}, {1, 2}}), 0);
  EXPECT_EQ(countCrossings({{0, 1, 2}, {3, 4, 5}}, {{0, 5}, {1, 4}, {2, 3}}), 3);
}

TEST(AutoLayout, RemovesTheCrossingsOfABipartiteOrderAndKeepsLinksLeftToRight) {
  // a and b in that order; a feeds d and b feeds c: the layout must put d above c.
  const std::vector<LayoutBox> boxes = {{"a", {170, 80}}, {"b", {170, 80}}, {"c", {170, 80}}, {"d", {170, 80}}};
  const Edges edges = {{"a", "d"}, {"b", "c"}};
  const auto at = layeredLayout(boxes, edges);
  expectTidy(boxes, edges, at);
  EXPECT_LT(at.at("a").y(), at.at("b").y());
  EXPECT_LT(at.at("d").y(), at.at("c").y()) << "no crossing";
}

TEST(AutoLayout, ARandomDagIsTidyAndTheSameEveryTime) {
  std::mt19937 rng(3);
  std::vector<LayoutBox> boxes;
  Edges edges;
  for (int i = 0; i < 60; ++i) boxes.push_back({"n" + std::to_string(i), QSizeF(150 + rng() % 60, 60 + rng() % 120)});
  for (int i = 1; i < 60; ++i)
    for (int k = 0; k < 2; ++k) edges.push_back({"n" + std::to_string(rng() % i), "n" + std::to_string(i)});  // earlier to later: a DAG
  const auto at = layeredLayout(boxes, edges);
  expectTidy(boxes, edges, at);
  EXPECT_EQ(layeredLayout(boxes, edges), at);
  // A cycle (the runtime refuses one) still gets every node a place, without hanging.
  Edges cyclic = edges;
  cyclic.push_back({"n59", "n0"});
  EXPECT_EQ(layeredLayout(boxes, cyclic).size(), boxes.size());
}

TEST(EditorLayout, AGraphWithoutPositionsIsLaidOutAsItOpens) {
  auto w = openWindow(presets().parent_path() / "docs" / "graphs" / "leeperrysmith.json");
  const Graph& g = w->model().graph();
  std::vector<LayoutBox> boxes;
  Edges edges;
  std::map<std::string, QPointF> at;
  for (const auto& [id, n] : g.nodes()) {
    boxes.push_back({id, w->scene().nodeItem(id)->boundingRect().size()});
    at[id] = w->scene().nodeItem(id)->pos();
  }
  for (const Link& l : g.links()) edges.push_back({l.fromNode, l.toNode});
  ASSERT_GE(boxes.size(), 5u);
  expectTidy(boxes, edges, at);
  EXPECT_FALSE(w->model().isModified()) << "laying out is how it opened, not an edit";
  EXPECT_EQ(w->model().undoStack().count(), 0);
  EXPECT_TRUE(w->lastMessage().contains("laid out")) << w->lastMessage().toStdString();
}

TEST(EditorLayout, LInTheGraphViewLaysTheGraphOutAsOneUndoStep) {
  auto w = openWindow(fixtures() / "editor_small.json");
  const Graph& g = w->model().graph();
  ASSERT_GE(g.nodes().size(), 3u);
  // Stack every node on one spot, as a script would.
  std::map<std::string, QPointF> from, stacked;
  for (const auto& [id, n] : g.nodes()) from[id] = EditorModel::nodePosition(n), stacked[id] = QPointF(0, 0);
  w->model().moveNodes(from, stacked);
  const int steps = w->model().undoStack().count();
  w->view().setFocus();
  QTest::keyClick(&w->view(), Qt::Key_L);
  EXPECT_EQ(w->model().undoStack().count(), steps + 1);
  EXPECT_EQ(w->model().undoStack().undoText(), "Auto-layout");
  std::vector<LayoutBox> boxes;
  Edges edges;
  std::map<std::string, QPointF> at;
  for (const auto& [id, n] : g.nodes()) {
    boxes.push_back({id, w->scene().nodeItem(id)->boundingRect().size()});
    at[id] = EditorModel::nodePosition(n);
  }
  for (const Link& l : g.links()) edges.push_back({l.fromNode, l.toNode});
  expectTidy(boxes, edges, at);
  w->model().undoStack().undo();
  for (const auto& [id, n] : g.nodes()) EXPECT_EQ(EditorModel::nodePosition(n), QPointF(0, 0)) << "undo puts " << id << " back";
}
