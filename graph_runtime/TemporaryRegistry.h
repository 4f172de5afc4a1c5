#pragma once
// The temporary files this process has open (AtomicFile), kept where a signal
// handler can reach them: a fixed table of fixed-size slots, no allocation, no
// locks. The normal ways out of a write (commit, exception, cancellation)
// remove their own temporaries; removeOpenTemporaries() is for the one way
// that skips destructors, a process that must exit at once from a signal
// handler (skingraph-cook on a second Ctrl+C).

namespace skg {

// Returns the slot that holds `path`, for unregisterTemporary; -1 when it
// could not be registered (a path longer than a slot, or a full table).
int registerTemporary(const char* path);
// Empties the caller's own slot (-1: nothing). By slot, not by path: a search
// by path would read the other threads' slots while they are being emptied.
void unregisterTemporary(int slot);
// Async-signal-safe: unlinks every registered temporary. Returns how many.
int removeOpenTemporaries();
int openTemporaryCount();

}  // namespace skg
