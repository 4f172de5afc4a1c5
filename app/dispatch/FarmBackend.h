#pragma once
// Where farm jobs run: Slurm (sbatch with afterok dependencies, job arrays
// for wedges) or local background processes (the same plan, for machines and
// tests without a scheduler). Both run the scripts FarmDispatch writes, one
// per job, whose task N is `bash SCRIPT N` locally and SLURM_ARRAY_TASK_ID on
// Slurm; both report per task how it ended.

#include <atomic>
#include <filesystem>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

namespace skg {

struct FarmJobSpec {
  std::string name;
  std::filesystem::path script;             // bash; task index as $1 or SLURM_ARRAY_TASK_ID
  std::size_t tasks = 1;
  bool array = false;                       // submitted as a job array even with one task
  std::vector<int> after;                   // indices into the submitted list
  std::filesystem::path logDir;             // logs: <name>-<id>.log (Slurm) or <name>-<task>.log (local)
};

enum class TaskState { Pending, Running, Completed, Failed, Cancelled, NeverRan };
const char* taskStateName(TaskState s);

struct FarmTaskOutcome {
  TaskState state = TaskState::Pending;
  std::string detail;               // the scheduler's state and reason, or the exit status
  std::filesystem::path log;
  double seconds = 0.0;             // wall time as the dispatcher saw it
};

struct FarmJobOutcome {
  std::string id;                   // Slurm job id, or "local"
  std::vector<FarmTaskOutcome> tasks;
  bool ok() const;
};

struct FarmRunOptions {
  std::string partition;                    // --partition (Slurm)
  std::vector<std::string> sbatchArgs;      // --sbatch-arg: site options (--account=..., --qos=...)
  int localJobs = 1;                        // --local-jobs: local processes at once
  double pollSeconds = 0.5;                 // how often the scheduler is asked
  const std::atomic<bool>* stop = nullptr;  // set on SIGINT/SIGTERM: cancel everything
};

class FarmBackend {
public:
  virtual ~FarmBackend() = default;
  virtual const char* name() const = 0;
  // Submits or starts every job and waits until each has ended or can never
  // run; progress lines go to `out`. Throws std::runtime_error when the
  // scheduler cannot be used (sbatch missing, a submission refused).
  virtual std::vector<FarmJobOutcome> run(const std::vector<FarmJobSpec>& jobs, const FarmRunOptions& options, std::ostream& out) = 0;
};

// `text` as one word for bash: in single quotes, a quote as '\''.
std::string shellQuote(const std::string& text);

std::unique_ptr<FarmBackend> makeLocalBackend();
std::unique_ptr<FarmBackend> makeSlurmBackend();

}  // namespace skg
