// --dispatch slurm: one sbatch per job, in plan order, each with
// --dependency=afterok on the jobs it waits for; wedges as job arrays. The
// dispatcher then follows the jobs with squeue until each has ended, and
// cancels those that can never run because a job they wait for failed
// (Slurm would keep them pending with DependencyNeverSatisfied).
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "FarmBackend.h"

namespace skg {
namespace {

using Clock = std::chrono::steady_clock;

struct CommandOutput {
  int exitCode = -1;
  std::string text;
};

// Runs a command line through the shell, stdout and stderr together.
CommandOutput capture(const std::string& command) {
  CommandOutput r;
  FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.text.append(buf, n);
  const int status = ::pclose(p);
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

TaskState fromSlurm(const std::string& state) {
  if (state == "PENDING" || state == "CONFIGURING" || state == "REQUEUED" || state == "RESIZING" || state == "SUSPENDED")
    return TaskState::Pending;
  if (state == "RUNNING" || state == "COMPLETING" || state == "STAGE_OUT" || state == "SIGNALING") return TaskState::Running;
  if (state == "COMPLETED") return TaskState::Completed;
  if (state == "CANCELLED") return TaskState::Cancelled;
  return TaskState::Failed;  // FAILED, TIMEOUT, OUT_OF_MEMORY, NODE_FAIL, PREEMPTED, BOOT_FAIL, DEADLINE
}

// "3", "0-3", "0-3%2", "1,3,5-6": the task indices of one squeue line.
std::vector<std::size_t> taskIndices(const std::string& spec, std::size_t count) {
  std::vector<std::size_t> out;
  std::string s = spec.substr(0, spec.find('%'));
  if (!s.empty() && s.front() == '[') s = s.substr(1, s.size() - 2);
  std::stringstream ss(s);
  std::string part;
  while (std::getline(ss, part, ',')) {
    const auto dash = part.find('-');
    try {
      const std::size_t lo = std::stoul(part.substr(0, dash));
      const std::size_t hi = dash == std::string::npos ? lo : std::stoul(part.substr(dash + 1));
      for (std::size_t i = lo; i <= hi && i < count; ++i) out.push_back(i);
    } catch (const std::exception&) {
    }
  }
  return out;
}

class SlurmBackend final : public FarmBackend {
public:
  const char* name() const override { return "slurm"; }

  std::vector<FarmJobOutcome> run(const std::vector<FarmJobSpec>& jobs, const FarmRunOptions& options, std::ostream& out) override {
    if (capture("command -v sbatch").exitCode != 0) throw std::runtime_error("--dispatch slurm: sbatch is not on the PATH");
    std::vector<FarmJobOutcome> outcomes(jobs.size());
    std::vector<Clock::time_point> started(jobs.size(), Clock::now());
    for (std::size_t j = 0; j < jobs.size(); ++j) {
      const FarmJobSpec& job = jobs[j];
      outcomes[j].tasks.resize(job.tasks);
      const bool array = job.array || job.tasks > 1;
      std::string cmd = "sbatch --parsable --job-name=" + shellQuote("skg-" + job.name);
      const std::string log = (job.logDir / (job.name + (array ? "-%A_%a.log" : "-%j.log"))).string();
      cmd += " --output=" + shellQuote(log);
      if (array) cmd += " --array=0-" + std::to_string(job.tasks - 1);
      if (!options.partition.empty()) cmd += " --partition=" + shellQuote(options.partition);
      std::string deps;
      for (int a : job.after) deps += ":" + outcomes[a].id;
      if (!deps.empty()) cmd += " --dependency=afterok" + deps;
      for (const std::string& extra : options.sbatchArgs) cmd += " " + shellQuote(extra);
      cmd += " " + shellQuote(job.script.string());
      const CommandOutput r = capture(cmd);
      const std::string id = r.text.substr(0, r.text.find_first_of(";\n"));
      if (r.exitCode != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
        cancelAll(outcomes);
        throw std::runtime_error("sbatch refused job '" + job.name + "': " + r.text);
      }
      outcomes[j].id = id;
      for (std::size_t t = 0; t < job.tasks; ++t) {
        const std::string taskId = array ? id + "_" + std::to_string(t) : id;
        outcomes[j].tasks[t].log = job.logDir / (job.name + "-" + taskId + ".log");
      }
      out << "farm: submitted " << job.name << " as Slurm job " << id << (array ? " (array of " + std::to_string(job.tasks) + ")" : "")
          << (deps.empty() ? "" : ", after" + deps) << std::endl;
    }

    std::map<std::string, std::size_t> byId;
    for (std::size_t j = 0; j < jobs.size(); ++j) byId[outcomes[j].id] = j;
    std::string idList;
    for (const auto& o : outcomes) idList += (idList.empty() ? "" : ",") + o.id;
    bool cancelled = false;
    for (;;) {
      if (options.stop && options.stop->load() && !cancelled) {
        cancelAll(outcomes);
        cancelled = true;
      }
      // One squeue for every job: a farm's controller is shared.
      const CommandOutput q = capture("squeue -h --states=all -j " + idList + " -o '%F|%K|%i|%T|%r'");
      std::map<std::pair<std::size_t, std::size_t>, bool> seen;
      std::stringstream lines(q.text);
      std::string line;
      while (std::getline(lines, line)) {
        std::vector<std::string> f;
        std::stringstream ls(line);
        std::string field;
        while (std::getline(ls, field, '|')) f.push_back(field);
        if (f.size() < 5) continue;
        // %F: the array's job id (or the job's); %K: the task index or range ("N/A" for no array).
        auto it = byId.find(f[0]);
        if (it == byId.end()) continue;
        const std::size_t j = it->second;
        const std::vector<std::size_t> tasks = f[1] == "N/A" ? std::vector<std::size_t>{0} : taskIndices(f[1], jobs[j].tasks);
        for (std::size_t t : tasks) {
          FarmTaskOutcome& task = outcomes[j].tasks[t];
          seen[{j, t}] = true;
          if (task.state != TaskState::Pending && task.state != TaskState::Running) continue;
          TaskState s = fromSlurm(f[3]);
          if (s == TaskState::Pending && f[4] == "DependencyNeverSatisfied") {
            // It can never run: a job it waits for failed.
            capture("scancel " + f[2]);
            s = TaskState::NeverRan;
          }
          if (s == TaskState::Running && task.state == TaskState::Pending) started[j] = Clock::now();
          if (s != task.state && s != TaskState::Pending)
            out << "farm: " << jobs[j].name << (jobs[j].tasks > 1 ? "[" + std::to_string(t) + "]" : "") << " (" << f[2] << ") "
                << taskStateName(s) << std::endl;
          if (s != TaskState::Pending && s != TaskState::Running) {
            task.seconds = std::chrono::duration<double>(Clock::now() - started[j]).count();
            task.detail = f[3] + (f[4] == "None" ? "" : " (" + f[4] + ")");
          }
          task.state = s;
        }
      }
      // A job squeue no longer lists ended long ago (MinJobAge): it is judged by its log's presence only.
      bool pending = false;
      for (std::size_t j = 0; j < jobs.size(); ++j)
        for (std::size_t t = 0; t < jobs[j].tasks; ++t) {
          FarmTaskOutcome& task = outcomes[j].tasks[t];
          if (task.state != TaskState::Pending && task.state != TaskState::Running) continue;
          if (q.exitCode == 0 && !seen.count({j, t})) {
            task.state = TaskState::Failed;
            task.detail = "no longer known to Slurm (purged before it was seen to end)";
            continue;
          }
          pending = true;
        }
      if (!pending) break;
      std::this_thread::sleep_for(std::chrono::duration<double>(options.pollSeconds));
    }
    return outcomes;
  }

private:
  static void cancelAll(const std::vector<FarmJobOutcome>& outcomes) {
    std::string ids;
    for (const auto& o : outcomes)
      if (!o.id.empty()) ids += " " + o.id;
    if (!ids.empty()) capture("scancel" + ids);
  }
};

}  // namespace

std::unique_ptr<FarmBackend> makeSlurmBackend() { return std::make_unique<SlurmBackend>(); }

}  // namespace skg
