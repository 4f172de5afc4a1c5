// The editor driven as a user would: opening graphs, the palette, drag to
// connect, parameter edits seen in the 3D preview, undo.
#include <gtest/gtest.h>

#include <QDoubleSpinBox>
#include <QLineEdit>
#include <QListWidget>
#include <QSlider>
#include <QTest>

#include "CookScheduler.h"
#include "EditorModel.h"
#include "EditorTestSupport.h"
#include "GraphScene.h"
#include "GraphView.h"
#include "ImageViewer.h"
#include "Inspector.h"
#include "LinkItem.h"
#include "NodeItem.h"
#include "NodePalette.h"
#include "ParamEditors.h"
#include "PreviewWidget.h"
#include "graph_runtime/GraphFile.h"
#include "graph_runtime/values/NormalMapValue.h"
#include "support/TestPaths.h"

using namespace skg;
using namespace skg::test;

namespace {
std::filesystem::path smallGraph() { return fixtures() / "editor_small.json"; }

bool hasLink(const Graph& g, const std::string& from, const std::string& to) {
  for (const Link& l : g.links())
    if (l.fromNode + "." + l.fromPort == from && l.toNode + "." + l.toPort == to) return true;
  return false;
}
}  // namespace

TEST(EditorWindow, OpensTheDefaultGraphAndShowsTheHeadQuickly) {
  auto w = openWindow(presets() / "full_face.json");
  const Graph& g = w->model().graph();
  ASSERT_GT(g.nodes().size(), 30u);
  for (const auto& [id, n] : g.nodes()) EXPECT_NE(w->scene().nodeItem(id), nullptr) << id;
  EXPECT_EQ(w->scene().linkItems().size(), g.links().size());
  // The head (mesh, frames, albedo) is cooked first: it shows long before the face map.
  ASSERT_TRUE(waitFor([&] { return w->preview().hasHead(); }, 60));
  const QImage shot = previewImage(*w);
  const QColor centre = shot.pixelColor(shot.width() / 2, shot.height() / 2);
  EXPECT_GT(centre.red(), 40) << "the head should cover the middle of the preview";
  EXPECT_FALSE(w->model().isModified());
  // Closing an unmodified graph mid-cook neither prompts nor waits for the cook.
  EXPECT_TRUE(w->close());
}

TEST(EditorWindow, PaletteAddsANodeByFuzzyNameAndUndoRemovesIt) {
  EXPECT_GT(fuzzyScore("phst", "PhotometricStereo"), 0);
  EXPECT_LT(fuzzyScore("xyz", "PhotometricStereo"), 0);
  EXPECT_EQ(rankNodeTypes(editorRegistry(), "flat").front(), "Flatten");
  EXPECT_EQ(rankNodeTypes(editorRegistry(), "lafv").front(), "LafortuneView");

  auto w = openWindow(smallGraph());
  const std::size_t before = w->model().graph().nodes().size();
  w->view().setFocus();
  QTest::keyClick(w->view().viewport(), Qt::Key_Tab);
  QTest::keyClick(&w->view(), Qt::Key_Tab);
  ASSERT_TRUE(waitFor([&] { return w->palette().isVisible(); }, 5));
  QTest::keyClicks(w->palette().searchField(), "phstereo");
  ASSERT_GT(w->palette().list()->count(), 0);
  EXPECT_EQ(w->palette().list()->currentItem()->data(Qt::UserRole).toString(), "PhotometricStereo");
  QTest::keyClick(w->palette().searchField(), Qt::Key_Return);
  ASSERT_EQ(w->model().graph().nodes().size(), before + 1) << w->lastMessage().toStdString();
  int stereo = 0;
  for (const auto& [id, n] : w->model().graph().nodes()) stereo += n.type->name == "PhotometricStereo";
  EXPECT_EQ(stereo, 2);

  EXPECT_TRUE(w->model().isModified());
  w->model().undoStack().undo();
  EXPECT_EQ(w->model().graph().nodes().size(), before);
  EXPECT_FALSE(w->model().isModified());
  // A node whose defaults are not yet cookable (PhotoSet needs a folder) is still added.
  EXPECT_EQ(w->model().addNode("PhotoSet", QPointF(0, 600)), "");
}

TEST(EditorWindow, DraggingFromAnOutputToAnInputConnectsThem) {
  auto w = openWindow(smallGraph());
  std::string id;
  ASSERT_EQ(w->model().addNode("Flatten", QPointF(460, 420), &id), "");
  w->view().frameAll();
  QApplication::processEvents();
  PortItem* from = w->scene().nodeItem("ps")->output("normals");
  PortItem* to = w->scene().nodeItem(id)->input("normals");
  dragInView(*w, from->anchor(), to->anchor());
  EXPECT_TRUE(hasLink(w->model().graph(), "ps.normals", id + ".normals"));
  EXPECT_EQ(w->scene().linkItems().size(), w->model().graph().links().size());
  // One undo step removes the link, the next the node.
  w->model().undoStack().undo();
  EXPECT_FALSE(hasLink(w->model().graph(), "ps.normals", id + ".normals"));
  EXPECT_TRUE(w->model().graph().hasNode(id));
}

TEST(EditorWindow, AnInvalidConnectionIsRefusedWithTheReason) {
  auto w = openWindow(smallGraph());
  w->view().frameAll();
  QApplication::processEvents();
  const std::size_t links = w->model().graph().links().size();
  // A Mesh output onto a NormalMap input.
  dragInView(*w, w->scene().nodeItem("head")->output("mesh")->anchor(), w->scene().nodeItem("flat")->input("normals")->anchor());
  EXPECT_EQ(w->model().graph().links().size(), links);
  EXPECT_TRUE(hasLink(w->model().graph(), "ps.normals", "flat.normals")) << "the existing link stays";
  EXPECT_TRUE(w->lastMessage().contains("refused")) << w->lastMessage().toStdString();
  EXPECT_TRUE(w->lastMessage().contains("Mesh")) << w->lastMessage().toStdString();
  EXPECT_FALSE(w->model().isModified());
}

TEST(EditorWindow, ABrdfEditChangesThePreviewWithoutRecomputingAndUndoRestoresIt) {
  auto w = openWindow(smallGraph());
  ASSERT_TRUE(waitCooked(*w));
  ASSERT_TRUE(w->preview().hasNormalMap());
  // Selecting the node shows it in the 2D viewer, which cooks it (as a proxy
  // first, with the proxy of its mesh's frames): that is the selection's
  // work, not the edit's, so it settles before the counts are taken.
  w->scene().selectNodes({"render"});
  ASSERT_EQ(w->inspector().node(), "render");
  ASSERT_TRUE(waitCooked(*w));
  const QImage before = previewImage(*w);
  const int computed = w->scheduler().computedTotal();
  const int uploads = w->preview().uploads();

  ParamEditor* diffuse = w->inspector().editor("diffuse_scale");
  ASSERT_NE(diffuse, nullptr);
  auto* field = diffuse->findChild<QDoubleSpinBox*>("field");
  ASSERT_NE(field, nullptr);
  field->setValue(3.0);
  const int frames = w->preview().framesDrawn();
  ASSERT_TRUE(waitFor([&] { return w->preview().framesDrawn() > frames; }, 5));
  const QImage edited = previewImage(*w);
  EXPECT_GT(meanAbsDifference(before, edited), 5.0);
  waitFor([] { return false; }, 0.3);  // any cook the edit started would have begun by now
  // Nothing upstream is recomputed (that would be the mesh, frames and maps:
  // at least 3 nodes). The edited node's own image may be, for its
  // thumbnail, as a proxy and then in full; on a loaded machine that stage
  // can land inside this window.
  EXPECT_LE(w->scheduler().computedTotal() - computed, 2) << "a BRDF edit recomputes nothing upstream";
  EXPECT_EQ(w->preview().uploads(), uploads) << "nor re-uploads a texture";

  w->model().undoStack().undo();
  const int frames2 = w->preview().framesDrawn();
  ASSERT_TRUE(waitFor([&] { return w->preview().framesDrawn() > frames2; }, 5));
  EXPECT_LT(meanAbsDifference(before, previewImage(*w)), 0.5);
  EXPECT_DOUBLE_EQ(field->value(), 1.0) << "the inspector follows undo";
}

TEST(EditorWindow, FineStructureToggleShowsThePaperFigure7Difference) {
  auto w = openWindow(smallGraph());
  ASSERT_TRUE(waitCooked(*w));
  const QImage with = previewImage(*w);
  w->model().setParam("render", "fine_structure", ParamValue(false));
  waitCooked(*w);
  const QImage without = previewImage(*w);
  EXPECT_GT(meanAbsDifference(with, without), 0.5);
}

TEST(EditorWindow, ASliderDragIsOneUndoStep) {
  auto w = openWindow(smallGraph());
  w->scene().selectNodes({"render"});
  auto* slider = w->inspector().editor("exposure")->findChild<QSlider*>("slider");
  ASSERT_NE(slider, nullptr);
  const int steps = w->model().undoStack().count();
  slider->setSliderDown(true);
  for (int v = 10; v <= 200; v += 10) slider->setValue(v);
  slider->setSliderDown(false);
  EXPECT_EQ(w->model().undoStack().count(), steps + 1);
  EXPECT_GT(w->model().graph().node("render").params.getFloat("exposure"), 5.0);
  w->model().undoStack().undo();
  EXPECT_DOUBLE_EQ(w->model().graph().node("render").params.getFloat("exposure"), 2.5);
}

TEST(EditorWindow, AnOutOfRangeValueIsRefusedWithAMessage) {
  auto w = openWindow(smallGraph());
  const std::string why = w->model().setParam("grow", "width", ParamValue(std::int64_t(5)));
  EXPECT_NE(why.find("grow"), std::string::npos) << why;
  EXPECT_NE(why.find("width"), std::string::npos) << why;
  EXPECT_EQ(w->model().graph().node("grow").params.getInt("width"), 512);
  EXPECT_FALSE(w->model().isModified());
}

TEST(EditorWindow, CopyPasteAndDuplicateAddNodesWithTheirInnerLinks) {
  auto w = openWindow(smallGraph());
  w->scene().selectNodes({"ps", "flat"});
  w->copySelection();
  const std::size_t nodes = w->model().graph().nodes().size(), links = w->model().graph().links().size();
  w->paste();
  EXPECT_EQ(w->model().graph().nodes().size(), nodes + 2);
  EXPECT_EQ(w->model().graph().links().size(), links + 1) << "ps -> flat comes along, the mold link does not";
  const auto pasted = w->scene().selectedNodes();
  ASSERT_EQ(pasted.size(), 2u);
  for (const auto& id : pasted) EXPECT_TRUE(id != "ps" && id != "flat") << id;
  w->duplicateSelection();
  EXPECT_EQ(w->model().graph().nodes().size(), nodes + 4);
  w->model().undoStack().undo();
  w->model().undoStack().undo();
  EXPECT_EQ(w->model().graph().nodes().size(), nodes);
  EXPECT_EQ(w->model().graph().links().size(), links);
}

TEST(EditorWindow, DeleteAndUndoRestoreNodesAndTheirLinks) {
  auto w = openWindow(smallGraph());
  const nlohmann::json before = graphToJson(w->model().graph());
  w->scene().selectNodes({"flat"});
  w->deleteSelection();
  EXPECT_FALSE(w->model().graph().hasNode("flat"));
  EXPECT_EQ(w->scene().nodeItem("flat"), nullptr);
  w->model().undoStack().undo();
  EXPECT_EQ(graphToJson(w->model().graph()), before);
  EXPECT_EQ(w->scene().linkItems().size(), w->model().graph().links().size());
}

TEST(EditorWindow, RegionPointsAreDraggedOnTheAlbedoInOneUndoStep) {
  auto w = openWindow(presets() / "full_face.json");
  w->scene().selectNodes({"regions"});
  ImageCanvas* canvas = w->viewer().canvas();
  ASSERT_TRUE(waitFor([&] { return !canvas->image().isNull(); }, 60)) << "the labels should cook";
  const auto points = w->model().graph().node("regions").params.getPoints("points");
  const QPointF start = canvas->uvToWidget(QPointF(points[0].position.x, points[0].position.y));
  const int steps = w->model().undoStack().count();
  QTest::mousePress(canvas, Qt::LeftButton, Qt::NoModifier, start.toPoint());
  for (int i = 1; i <= 5; ++i) {
    QMouseEvent move(QEvent::MouseMove, start + QPointF(6 * i, 0), canvas->mapToGlobal(start + QPointF(6 * i, 0)),
                     Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(canvas, &move);
  }
  QTest::mouseRelease(canvas, Qt::LeftButton, Qt::NoModifier, (start + QPointF(30, 0)).toPoint());
  const auto moved = w->model().graph().node("regions").params.getPoints("points");
  EXPECT_GT(moved[0].position.x, points[0].position.x + 0.001);
  EXPECT_NEAR(moved[0].position.y, points[0].position.y, 0.01);
  EXPECT_EQ(w->model().undoStack().count(), steps + 1);
  w->model().undoStack().undo();
  EXPECT_EQ(w->model().graph().node("regions").params.getPoints("points"), points);
}

TEST(EditorWindow, PreviewsCookAsAQuarterResolutionProxyFirstThenRefine) {
  auto w = openWindow({});
  std::vector<std::pair<bool, int>> deliveries;  // (proxy?, width) of each result for "grow"
  QObject::connect(&w->scheduler(), &CookScheduler::resultReady, [&](const std::string& node) {
    if (node != "grow") return;
    const auto r = w->scheduler().result("grow");
    const auto* n = dynamic_cast<const NormalMapValue*>(r->outputs.at(0).get());
    deliveries.emplace_back(w->scheduler().isProxy("grow"), n ? n->normals().cols : 0);
  });
  w->openFile(smallGraph());
  ASSERT_TRUE(waitCooked(*w));
  ASSERT_GE(deliveries.size(), 2u);
  EXPECT_TRUE(deliveries.front().first) << "the first picture is the proxy";
  EXPECT_EQ(deliveries.front().second, 128) << "a quarter of the 512-texel width";
  EXPECT_FALSE(deliveries.back().first);
  EXPECT_EQ(deliveries.back().second, 512);
  EXPECT_FALSE(w->scheduler().isProxy("grow"));
  // Thumbnails are made off the UI thread and arrive for every picture-producing node.
  for (const char* id : {"head", "mold", "ps", "flat", "grow"})
    EXPECT_TRUE(waitFor([&] { return w->scene().nodeItem(id)->hasThumbnail(); }, 10)) << id;
  EXPECT_FALSE(w->scene().nodeItem("render")->hasThumbnail()) << "renders live in the 3D preview";
}

TEST(EditorWindow, InsertPresetAddsItsNodesAsOneFramedUndoStep) {
  auto w = openWindow(smallGraph());
  const std::size_t nodes = w->model().graph().nodes().size();
  const int steps = w->model().undoStack().count();
  w->insertPresetNodes(presets() / "regions" / "nose.json");
  const Graph preset = loadGraph(presets() / "regions" / "nose.json", editorRegistry());
  ASSERT_EQ(w->model().graph().nodes().size(), nodes + preset.nodes().size()) << w->lastMessage().toStdString();
  for (const auto& [id, n] : preset.nodes()) EXPECT_TRUE(w->model().graph().hasNode("nose_" + id)) << id;
  EXPECT_EQ(w->model().graph().links().size(), loadGraph(smallGraph(), editorRegistry()).links().size() + preset.links().size());
  ASSERT_TRUE(w->model().graph().metadata.contains("editor"));
  EXPECT_EQ(w->model().graph().metadata["editor"]["frames"].size(), 1u) << "the preset comes framed";
  EXPECT_EQ(w->model().undoStack().count(), steps + 1);
  // Frames carry a comment, saved in the graph like the title.
  w->scene().editFrameComment(0, "grown for the nose");
  EXPECT_EQ(w->model().graph().metadata["editor"]["frames"][0]["comment"], "grown for the nose");
  w->model().undoStack().undo();
  w->model().undoStack().undo();
  EXPECT_EQ(w->model().graph().nodes().size(), nodes);
  EXPECT_FALSE(w->model().graph().metadata.contains("editor") && !w->model().graph().metadata["editor"]["frames"].empty());
}

TEST(EditorWindow, UnlinkingTheNormalMapShowsTheHeadFlatAgain) {
  auto w = openWindow(smallGraph());
  ASSERT_TRUE(waitCooked(*w));
  ASSERT_TRUE(w->preview().hasNormalMap());
  const QImage bumped = previewImage(*w);
  w->model().setParam("render", "fine_structure", ParamValue(false));
  waitCooked(*w);
  const QImage flat = previewImage(*w);
  w->model().undoStack().undo();
  for (const Link& l : w->model().graph().node("render").inputs)
    if (l.toPort == "normals") w->model().disconnectLink(l);
  waitCooked(*w);
  EXPECT_FALSE(w->preview().hasNormalMap());
  EXPECT_LT(meanAbsDifference(previewImage(*w), flat), 0.5) << "no normal map renders as fine structure off";
  EXPECT_GT(meanAbsDifference(previewImage(*w), bumped), 0.5);
}

TEST(EditorWindow, AFailingNodeShowsItsErrorOnTheNodeAndInTheViewer) {
  TempDir dir;
  {
    Graph g(editorRegistry());
    g.addNode("LoadImage", "img");
    g.setParamJson("img", "path", (dir / "missing.png").string());
    saveGraph(g, dir / "bad.json");
  }
  auto w = openWindow(dir / "bad.json");
  w->scene().selectNodes({"img"});
  ASSERT_TRUE(waitFor([&] { return w->scheduler().status("img").state == NodeState::Error; }, 30));
  waitFor([] { return false; }, 0.2);
  NodeItem* item = w->scene().nodeItem("img");
  EXPECT_EQ(item->status().state, NodeState::Error);
  EXPECT_TRUE(item->toolTip().contains("missing.png")) << item->toolTip().toStdString();
  EXPECT_TRUE(w->viewer().canvas()->image().isNull());
  // Pointing it at a real file clears the error: the node cooks and the viewer shows the picture.
  QImage picture(64, 32, QImage::Format_RGB32);
  picture.fill(qRgb(200, 120, 40));
  ASSERT_TRUE(picture.save(QString::fromStdString((dir / "present.png").string())));
  ASSERT_EQ(w->model().setParam("img", "path", ParamValue((dir / "present.png").string())), "");
  ASSERT_TRUE(waitFor([&] { return !w->viewer().canvas()->image().isNull(); }, 30));
  EXPECT_EQ(w->scheduler().status("img").state, NodeState::Clean);
  EXPECT_EQ(w->viewer().canvas()->image().size(), QSize(64, 32));
  EXPECT_NEAR(qRed(w->viewer().canvas()->image().pixel(10, 10)), 200, 2) << "shown as it is on disk (sRGB in, sRGB out)";
}
