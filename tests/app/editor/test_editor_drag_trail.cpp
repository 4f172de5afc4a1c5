// A dragged node leaves no trail: after a drag, what the X server shows of
// the graph view (QScreen::grabWindow reads the screen, stale pixels
// included) matches a fresh render of it (QWidget::grab repaints all of it).
#include <gtest/gtest.h>

#include <QGuiApplication>
#include <QScreen>

#include "EditorTestSupport.h"
#include "GraphScene.h"
#include "GraphView.h"
#include "NodeItem.h"

using namespace skg;
using namespace skg::test;

TEST(EditorDragTrail, ADraggedNodeLeavesNothingBehindOnScreen) {
  auto w = openWindow(fixtures() / "editor_small.json");
  w->resize(1600, 950);
  ASSERT_TRUE(waitCooked(*w));
  w->view().frameAll();
  waitFor([] { return false; }, 0.5);  // settle: thumbnails, minimap
  NodeItem* node = w->scene().nodeItem("flat");
  ASSERT_NE(node, nullptr);
  const QPointF grip = node->mapToScene(QPointF(40, 8));  // the header
  const QRect before = w->view().mapFromScene(node->sceneBoundingRect()).boundingRect();
  // The control, rendered (not read from the screen: a screen read here upsets the xcb window's later updates).
  const QImage renderedBefore = w->view().viewport()->grab().toImage().convertToFormat(QImage::Format_RGB32);
  dragInView(*w, grip, grip + QPointF(0, 260));
  waitFor([] { return false; }, 0.5);  // what a user sees half a second after letting go
  QWidget* vp = w->view().viewport();
  QScreen* screen = vp->screen();
  ASSERT_NE(screen, nullptr);
  const QImage onScreen = screen->grabWindow(vp->winId()).toImage().convertToFormat(QImage::Format_RGB32);
  const QImage fresh = vp->grab().toImage().convertToFormat(QImage::Format_RGB32);
  ASSERT_EQ(onScreen.size(), fresh.size());
  // Where the node was: the screen must show what a full repaint shows there (no stale node pixels).
  const QRect where = before.intersected(fresh.rect());
  auto differing = [&](const QImage& a, const QImage& b) {
    int n = 0;
    for (int y = where.top(); y <= where.bottom(); ++y)
      for (int x = where.left(); x <= where.right(); ++x) {
        const QRgb p = a.pixel(x, y), q = b.pixel(x, y);
        if (std::abs(qRed(p) - qRed(q)) + std::abs(qGreen(p) - qGreen(q)) + std::abs(qBlue(p) - qBlue(q)) > 24) ++n;
      }
    return n;
  };
  // The check can see a node: the picture before the drag differs there from the repaint after it.
  EXPECT_GT(differing(renderedBefore, fresh), where.width() * where.height() / 5);
  const int stale = differing(onScreen, fresh);
  EXPECT_LT(stale, where.width() * where.height() / 100) << stale << " of " << where.width() * where.height()
                                                         << " pixels where the node was still differ from a fresh repaint";
}
