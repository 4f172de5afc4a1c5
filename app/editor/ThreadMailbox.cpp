#include "ThreadMailbox.h"

#include <QCoreApplication>
#include <QEvent>
#include <QPointer>
#include <QRunnable>
#include <QThreadPool>

#include "graph_runtime/ThreadHandoff.h"

namespace skg {
namespace {

QEvent::Type mailEventType() {
  static const auto type = static_cast<QEvent::Type>(QEvent::registerEventType());
  return type;
}

// Owned by Qt once posted: delivered and deleted on the receiving thread, or
// deleted there unrun when the receiver goes first. Both acquire first.
class MailEvent : public QEvent {
public:
  explicit MailEvent(std::function<void()> fn) : QEvent(mailEventType()), fn_(std::move(fn)) {}
  ~MailEvent() override { handoffAcquire(this); }
  void run() {
    handoffAcquire(this);
    fn_();
  }

private:
  std::function<void()> fn_;
};

class HandoffRunnable : public QRunnable {
public:
  explicit HandoffRunnable(std::function<void()> fn) : fn_(std::move(fn)) { setAutoDelete(true); }
  ~HandoffRunnable() override { handoffAcquire(this); }
  void run() override {
    handoffAcquire(this);
    fn_();
  }

private:
  std::function<void()> fn_;
};

}  // namespace

void ThreadMailbox::post(std::function<void()> fn) {
  auto* event = new MailEvent(std::move(fn));
  handoffRelease(event);
  QCoreApplication::postEvent(this, event);
}

void ThreadMailbox::customEvent(QEvent* event) {
  if (event->type() == mailEventType()) static_cast<MailEvent*>(event)->run();
}

ThreadMailbox* applicationMailbox() {
  static QPointer<ThreadMailbox> mailbox;  // a new one if the application is created again
  if (!mailbox) mailbox = new ThreadMailbox(QCoreApplication::instance());
  return mailbox;
}

void runOnThreadPool(std::function<void()> fn) {
  auto* task = new HandoffRunnable(std::move(fn));
  handoffRelease(task);
  QThreadPool::globalInstance()->start(task);
}

}  // namespace skg
