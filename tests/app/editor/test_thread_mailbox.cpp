// The editor's background pool (thumbnail pictures): its work runs below the
// cooks' priority, it says when it is busy, what it posts back reaches the
// UI thread in order, and a thumbnail request superseded before it runs is
// skipped.
#include <gtest/gtest.h>

#include <atomic>
#include <vector>

#include <QThread>

#ifdef __linux__
#include <sys/resource.h>
#include <unistd.h>
#endif

#include "EditorTestSupport.h"
#include "GraphScene.h"
#include "NodeItem.h"
#include "ThreadMailbox.h"

using namespace skg;
using namespace skg::test;

TEST(BackgroundPool, RunsItsWorkBelowTheCooksPriority) {
#ifndef __linux__
  GTEST_SKIP() << "thread nice values are Linux's";
#else
  std::atomic<int> nice{-100};
  std::atomic<bool> offUiThread{false};
  const int uiNice = getpriority(PRIO_PROCESS, static_cast<id_t>(gettid()));
  runOnThreadPool([&] {
    offUiThread = QThread::currentThread() != qApp->thread();
    nice = getpriority(PRIO_PROCESS, static_cast<id_t>(gettid()));
  });
  ASSERT_TRUE(waitFor([&] { return nice != -100; }, 10));
  EXPECT_TRUE(offUiThread);
  EXPECT_EQ(nice, std::min(19, uiNice + 10)) << "a picture must yield to a cook";
  EXPECT_EQ(getpriority(PRIO_PROCESS, static_cast<id_t>(gettid())), uiNice) << "only the pool's threads are lowered";
#endif
}

TEST(BackgroundPool, IsBusyWhileWorkRunsAndPostsBackInOrder) {
  std::atomic<bool> release{false};
  std::vector<int> delivered;
  ThreadMailbox* ui = applicationMailbox();
  runOnThreadPool([&, ui] {
    while (!release) QThread::msleep(1);
    for (int i = 0; i < 5; ++i) ui->post([&, i] { delivered.push_back(i); });
  });
  EXPECT_TRUE(threadPoolBusy());
  QThread::msleep(20);
  EXPECT_TRUE(threadPoolBusy()) << "the task is still waiting";
  release = true;
  ASSERT_TRUE(waitFor([&] { return !threadPoolBusy() && delivered.size() == 5; }, 10));
  EXPECT_EQ(delivered, (std::vector<int>{0, 1, 2, 3, 4}));
}

TEST(BackgroundPool, AThumbnailRequestSupersededBeforeItRunsIsSkipped) {
  auto w = openWindow(fixtures() / "editor_small.json");
  ASSERT_TRUE(waitCooked(*w));
  ASSERT_TRUE(waitFor([] { return !threadPoolBusy(); }, 30));
  GraphScene& scene = w->scene();
  // Hold every pool thread, so that requests queue as they do behind a burst of results.
  std::atomic<bool> release{false};
  std::atomic<int> holding{0};
  const int threads = std::max(1, QThread::idealThreadCount());
  for (int i = 0; i < threads; ++i)
    runOnThreadPool([&] {
      ++holding;
      while (!release) QThread::msleep(1);
    });
  ASSERT_TRUE(waitFor([&] { return holding == threads; }, 10));
  const int drawn = scene.thumbnailsDrawn(), skipped = scene.thumbnailsSkipped();
  for (int i = 0; i < 3; ++i) scene.updateThumbnail("mold");
  release = true;
  ASSERT_TRUE(waitFor([] { return !threadPoolBusy(); }, 30));
  EXPECT_EQ(scene.thumbnailsDrawn() - drawn, 1) << "only the latest request is drawn";
  EXPECT_EQ(scene.thumbnailsSkipped() - skipped, 2);
  EXPECT_TRUE(waitFor([&] { return scene.nodeItem("mold")->hasThumbnail(); }, 10));
}
