// The editor tests need a QApplication on a real display (xvfb, xcb): the
// 3D preview is a QOpenGLWidget, which Qt's offscreen platform cannot run.
#include <gtest/gtest.h>

#include <QApplication>

#include "EditorApp.h"
#include "ProcessResources.h"

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  // Listing tests (ctest's discovery) needs no display.
  if (testing::GTEST_FLAG(list_tests)) return RUN_ALL_TESTS();
  skg::prepareEditorProcess();
  QApplication app(argc, argv);
  const int code = RUN_ALL_TESTS();
  skg::releaseProcessResources();  // as the editor does before it exits
  return code;
}
