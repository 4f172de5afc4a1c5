#pragma once
// Happens-before edges that ThreadSanitizer cannot see by itself.
//
// The evaluator hands work to TBB tasks; TBB orders a task after the code
// that spawned it, and task_group::wait() after every task, but Debian's
// libtbb is not instrumented, so ThreadSanitizer sees the node results and
// statuses cross threads with no synchronisation and reports races that
// cannot happen. These calls state the edges TBB provides, on the data they
// protect: release before a task is handed over, acquire where it starts (and
// the same around wait()). In builds without ThreadSanitizer they are empty.

#if defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define SKINGRAPH_TSAN 1
#endif
#endif
#if defined(__SANITIZE_THREAD__)
#define SKINGRAPH_TSAN 1
#endif

#ifdef SKINGRAPH_TSAN
#include <sanitizer/tsan_interface.h>
#endif

namespace skg {

inline void handoffRelease([[maybe_unused]] const void* what) {
#ifdef SKINGRAPH_TSAN
  __tsan_release(const_cast<void*>(what));
#endif
}

inline void handoffAcquire([[maybe_unused]] const void* what) {
#ifdef SKINGRAPH_TSAN
  __tsan_acquire(const_cast<void*>(what));
#endif
}

}  // namespace skg
