#include "EditorTestSupport.h"

#include <QAbstractButton>
#include <QElapsedTimer>
#include <QMessageBox>
#include <QThread>
#include <QTimer>

#include "CookScheduler.h"
#include "GraphView.h"
#include "PreviewWidget.h"

namespace skg::test {

const NodeRegistry& editorRegistry() {
  static const NodeRegistry registry = [] {
    NodeRegistry r;
    registerBuiltinNodes(r);
    return r;
  }();
  return registry;
}

std::unique_ptr<MainWindow> openWindow(const std::filesystem::path& graph) {
  EditorOptions o;
  o.presetDir = presets();
  o.offerRecovery = false;
  o.cacheBytes = std::size_t(2) << 30;
  auto w = std::make_unique<MainWindow>(editorRegistry(), o);
  w->show();
  if (!graph.empty()) w->openFile(graph);
  waitFor([&] { return w->isVisible(); }, 5);
  return w;
}

bool waitFor(const std::function<bool()>& pred, double seconds) {
  QElapsedTimer t;
  t.start();
  while (!pred()) {
    if (t.elapsed() > seconds * 1000) return false;
    QApplication::processEvents(QEventLoop::AllEvents, 20);
    QThread::msleep(5);
  }
  return true;
}

bool waitCooked(MainWindow& w, double seconds) {
  // Cooked means the full-resolution results, not the quarter-resolution
  // proxies the preview shows first (it says "proxy" while it does).
  const bool cooked = waitFor(
      [&] { return !w.scheduler().busy() && w.preview().hasHead() && !w.preview().statusText().contains("proxy"); }, seconds);
  // Let the last results reach the preview and draw, and the lower-priority
  // stages (thumbnails) finish: settled when nothing is computed or
  // uploaded for a while. On a loaded machine those stages run late.
  int computed = -1, uploads = -1;
  waitFor(
      [&] {
        const int frames = w.preview().framesDrawn();
        w.preview().update();
        waitFor([&] { return w.preview().framesDrawn() > frames; }, 5);
        waitFor([] { return false; }, 0.3);
        const bool still = !w.scheduler().busy() && w.scheduler().computedTotal() == computed && w.preview().uploads() == uploads;
        computed = w.scheduler().computedTotal();
        uploads = w.preview().uploads();
        return still;
      },
      seconds);
  return cooked;
}

QImage previewImage(MainWindow& w) { return w.preview().grabFramebuffer().convertToFormat(QImage::Format_RGB32); }

double meanAbsDifference(const QImage& a, const QImage& b) {
  if (a.size() != b.size() || a.isNull()) return 1e9;
  double sum = 0;
  for (int y = 0; y < a.height(); ++y) {
    const auto* pa = reinterpret_cast<const QRgb*>(a.constScanLine(y));
    const auto* pb = reinterpret_cast<const QRgb*>(b.constScanLine(y));
    for (int x = 0; x < a.width(); ++x)
      sum += std::abs(qRed(pa[x]) - qRed(pb[x])) + std::abs(qGreen(pa[x]) - qGreen(pb[x])) + std::abs(qBlue(pa[x]) - qBlue(pb[x]));
  }
  return sum / (3.0 * a.width() * a.height());
}

void dragInView(MainWindow& w, QPointF fromScene, QPointF toScene) {
  QWidget* vp = w.view().viewport();
  const QPointF a = w.view().mapFromScene(fromScene), b = w.view().mapFromScene(toScene);
  auto send = [&](QEvent::Type type, QPointF at, Qt::MouseButton button, Qt::MouseButtons buttons) {
    QMouseEvent e(type, at, vp->mapToGlobal(at), button, buttons, Qt::NoModifier);
    QApplication::sendEvent(vp, &e);
    QApplication::processEvents();
  };
  send(QEvent::MouseButtonPress, a, Qt::LeftButton, Qt::LeftButton);
  for (int i = 1; i <= 8; ++i) send(QEvent::MouseMove, a + (b - a) * (i / 8.0), Qt::NoButton, Qt::LeftButton);
  send(QEvent::MouseButtonRelease, b, Qt::LeftButton, Qt::NoButton);
}

void answerNextMessageBox(int button, QString* text) {
  auto* timer = new QTimer;
  timer->setInterval(20);
  QObject::connect(timer, &QTimer::timeout, [timer, button, text] {
    auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
    if (!box) return;
    if (text) *text = box->text();
    if (QAbstractButton* b = box->button(QMessageBox::StandardButton(button))) b->click();
    timer->stop();
    timer->deleteLater();
  });
  timer->start();
}

}  // namespace skg::test
