#include "ThreadMailbox.h"

#include <QCoreApplication>
#include <QEvent>
#include <QPointer>
#include <QRunnable>
#include <QThreadPool>

#include "graph_runtime/ThreadHandoff.h"

#ifdef __linux__
#include <sys/resource.h>
#include <unistd.h>
#endif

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

// Once per pool thread. Linux applies a nice value to one thread when given
// its thread id; QThread::LowPriority does nothing under SCHED_OTHER, and
// IdlePriority (SCHED_IDLE) would starve the pictures for a whole full cook.
void lowerThisThreadsPriority() {
  thread_local bool lowered = false;
  if (lowered) return;
  lowered = true;
#ifdef __linux__
  (void)setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), 10);  // best effort: a refusal leaves it at normal priority
#endif
}

QThreadPool* backgroundPool() {
  static QPointer<QThreadPool> pool;  // a new one if the application is created again
  if (!pool) pool = new QThreadPool(QCoreApplication::instance());
  return pool;
}

class HandoffRunnable : public QRunnable {
public:
  explicit HandoffRunnable(std::function<void()> fn) : fn_(std::move(fn)) { setAutoDelete(true); }
  ~HandoffRunnable() override { handoffAcquire(this); }
  void run() override {
    handoffAcquire(this);
    lowerThisThreadsPriority();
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
  // The pool first: qApp deletes its children in the order they were made,
  // so the pool (waiting for its tasks, which post here) goes before this.
  (void)backgroundPool();
  if (!mailbox) mailbox = new ThreadMailbox(QCoreApplication::instance());
  return mailbox;
}

void runOnThreadPool(std::function<void()> fn) {
  auto* task = new HandoffRunnable(std::move(fn));
  handoffRelease(task);
  backgroundPool()->start(task);
}

bool threadPoolBusy() { return backgroundPool()->activeThreadCount() > 0; }

}  // namespace skg
