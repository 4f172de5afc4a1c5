#pragma once
// Helpers for the editor's GUI tests: a window on a test graph, waiting
// with the event loop running, and real mouse gestures on the graph view.

#include <chrono>
#include <functional>
#include <memory>

#include <QApplication>
#include <QImage>
#include <QMouseEvent>

#include "BuiltinNodes.h"
#include "MainWindow.h"
#include "support/TestPaths.h"

namespace skg::test {

const NodeRegistry& editorRegistry();
std::unique_ptr<MainWindow> openWindow(const std::filesystem::path& graph);
// Runs the event loop until pred() or the timeout; returns pred().
bool waitFor(const std::function<bool()>& pred, double seconds);
// Waits for every wanted cook and a preview frame with the head.
bool waitCooked(MainWindow& w, double seconds = 120);
QImage previewImage(MainWindow& w);  // the 3D preview's current frame
double meanAbsDifference(const QImage& a, const QImage& b);
// A press-move-release drag between two scene points on the graph view.
void dragInView(MainWindow& w, QPointF fromScene, QPointF toScene);
// Clicks a button of the next modal message box when it appears; returns its text through `text`.
void answerNextMessageBox(int button, QString* text);

}  // namespace skg::test
