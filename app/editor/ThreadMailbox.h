#pragma once
// Work handed between the editor's threads: results from the cook workers to
// the UI thread, thumbnails to the editor's background pool and back.
//
// Qt's queued calls and its pool order the receiving side after the posting
// side, but Qt is not instrumented, so ThreadSanitizer cannot see that order:
// every capture of a queued lambda (a result map, a status, a picture) looked
// to it like a race between the worker that built it and the UI thread that
// reads it. Here the handed-over function is built completely, then released
// (graph_runtime/ThreadHandoff.h), and only then given to Qt; the receiving
// side acquires it before running or destroying it. Nothing else changes:
// the function runs on the receiving thread's event loop, in posting order,
// and is dropped unrun if the mailbox is destroyed first.

#include <functional>

#include <QObject>

namespace skg {

class ThreadMailbox : public QObject {
public:
  explicit ThreadMailbox(QObject* parent = nullptr) : QObject(parent) {}
  // Runs `fn` later on the thread this mailbox lives in; callable from any thread.
  void post(std::function<void()> fn);

protected:
  void customEvent(QEvent* event) override;
};

// A mailbox on the UI thread that lives as long as the application (a child
// of qApp); call on the UI thread, post to it from anywhere until qApp goes.
ThreadMailbox* applicationMailbox();

// Runs `fn` on the editor's background pool: work that shows results
// already cooked (thumbnail pictures) and must not slow the next cook. Its
// threads run at a lower scheduling priority (nice 10 on Linux), so while a
// cook wants both cores a picture gets about a tenth of one: an edit's proxy
// cook is not held back by pictures of the results before it, and the
// pictures still arrive while a long full cook runs. The pool is a child of
// qApp (call on the UI thread first; it waits for its tasks when qApp goes).
void runOnThreadPool(std::function<void()> fn);
// True while the background pool has work queued or running.
bool threadPoolBusy();

}  // namespace skg
