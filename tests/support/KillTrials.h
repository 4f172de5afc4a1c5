#pragma once
// kill -9 at random moments while a process writes one file, over and over:
// after each kill the final path must hold the old file or the whole new one.
#include <filesystem>
#include <functional>
#include <string>

namespace skg::test {

struct KillTrialCounts {
  int trials = 0;
  int killedMidWrite = 0;  // a SkinGraph temporary was left beside the file: the kill landed in a write
  int leftAfterSweep = 0;  // temporaries the next process's sweep did not remove (must be 0)
};

// For each trial: forks a child that calls `prepare` (building its data, not
// timed) and then the write it returns, over and over; once the child reports
// it is ready, the parent kills it with SIGKILL: on even trials after a
// random 1-`maxDelayMs` ms, on odd trials the moment a SkinGraph temporary
// appears in `folder` (a fast write is otherwise rarely caught in the act),
// then calls
// `check(trial)` in the parent, which asserts on what `folder` holds, and
// sweeps the folder as the next SkinGraph process to write there would.
// Deterministic for a seed (the moments, not what the child reached).
KillTrialCounts runKillTrials(int trials, const std::filesystem::path& folder,
                              const std::function<std::function<void()>()>& prepare,
                              const std::function<void(int trial)>& check, unsigned seed = 1, int maxDelayMs = 60);

// SkinGraph temporaries in a folder (graph_runtime/AtomicFile.h names them).
int temporariesIn(const std::filesystem::path& folder);

}  // namespace skg::test
