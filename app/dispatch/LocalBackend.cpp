// --dispatch local: the plan's jobs as background processes on this machine,
// each started when the jobs it waits for have ended well.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <map>
#include <ostream>
#include <stdexcept>
#include <thread>

#include "FarmBackend.h"

extern char** environ;

namespace skg {
namespace {

using Clock = std::chrono::steady_clock;

class LocalBackend final : public FarmBackend {
public:
  const char* name() const override { return "local"; }

  std::vector<FarmJobOutcome> run(const std::vector<FarmJobSpec>& jobs, const FarmRunOptions& options, std::ostream& out) override {
    std::vector<FarmJobOutcome> outcomes(jobs.size());
    for (std::size_t j = 0; j < jobs.size(); ++j) {
      outcomes[j].id = "local";
      outcomes[j].tasks.resize(jobs[j].tasks);
    }
    struct Running {
      std::size_t job, task;
      Clock::time_point started;
    };
    std::map<pid_t, Running> running;
    const int slots = std::max(1, options.localJobs);
    auto jobDone = [&](std::size_t j) {
      for (const FarmTaskOutcome& t : outcomes[j].tasks)
        if (t.state == TaskState::Pending || t.state == TaskState::Running) return false;
      return true;
    };
    for (;;) {
      const bool stopping = options.stop && options.stop->load();
      if (stopping) {
        for (const auto& [pid, r] : running) ::kill(pid, SIGTERM);
      }
      // Start what may start.
      for (std::size_t j = 0; j < jobs.size() && !stopping; ++j) {
        bool ready = true, doomed = false;
        for (int a : jobs[j].after) {
          if (!jobDone(a)) ready = false;
          else if (!outcomes[a].ok()) doomed = true;
        }
        for (std::size_t t = 0; t < jobs[j].tasks; ++t) {
          FarmTaskOutcome& task = outcomes[j].tasks[t];
          if (task.state != TaskState::Pending) continue;
          if (doomed) {
            task.state = TaskState::NeverRan;
            task.detail = "a job it waits for failed";
            continue;
          }
          if (!ready || static_cast<int>(running.size()) >= slots) continue;
          task.log = jobs[j].logDir / (jobs[j].name + "-" + std::to_string(t) + ".log");
          const pid_t pid = start(jobs[j].script, t, task.log);
          task.state = TaskState::Running;
          running[pid] = {j, t, Clock::now()};
          out << "farm: " << jobs[j].name << (jobs[j].tasks > 1 ? "[" + std::to_string(t) + "]" : "") << " started (pid " << pid
              << ")" << std::endl;
        }
      }
      if (running.empty()) break;
      int status = 0;
      // Polled, so that a stop request is seen while children run.
      const pid_t pid = ::waitpid(-1, &status, WNOHANG);
      if (pid == 0 || (pid < 0 && errno == EINTR)) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        continue;
      }
      if (pid < 0) break;
      auto it = running.find(pid);
      if (it == running.end()) continue;
      FarmTaskOutcome& task = outcomes[it->second.job].tasks[it->second.task];
      task.seconds = std::chrono::duration<double>(Clock::now() - it->second.started).count();
      if (WIFEXITED(status)) {
        task.state = WEXITSTATUS(status) == 0 ? TaskState::Completed : stopping ? TaskState::Cancelled : TaskState::Failed;
        task.detail = "exit code " + std::to_string(WEXITSTATUS(status));
      } else {
        task.state = stopping ? TaskState::Cancelled : TaskState::Failed;
        task.detail = "killed by signal " + std::to_string(WTERMSIG(status));
      }
      out << "farm: " << jobs[it->second.job].name
          << (jobs[it->second.job].tasks > 1 ? "[" + std::to_string(it->second.task) + "]" : "") << " " << taskStateName(task.state)
          << " (" << task.detail << ")" << std::endl;
      running.erase(it);
    }
    for (FarmJobOutcome& o : outcomes)
      for (FarmTaskOutcome& t : o.tasks)
        if (t.state == TaskState::Pending) {
          t.state = TaskState::Cancelled;
          t.detail = "the dispatch was interrupted";
        }
    return outcomes;
  }

private:
  static pid_t start(const std::filesystem::path& script, std::size_t task, const std::filesystem::path& log) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    const std::string scriptText = script.string(), taskText = std::to_string(task);
    char* argv[] = {const_cast<char*>("/bin/bash"), const_cast<char*>(scriptText.c_str()), const_cast<char*>(taskText.c_str()), nullptr};
    pid_t pid = -1;
    const int rc = ::posix_spawn(&pid, "/bin/bash", &actions, nullptr, argv, environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) throw std::runtime_error("cannot start " + scriptText + ": " + std::strerror(rc));
    return pid;
  }
};

}  // namespace

const char* taskStateName(TaskState s) {
  switch (s) {
    case TaskState::Pending: return "pending";
    case TaskState::Running: return "running";
    case TaskState::Completed: return "completed";
    case TaskState::Failed: return "failed";
    case TaskState::Cancelled: return "cancelled";
    case TaskState::NeverRan: return "never ran";
  }
  return "?";
}

bool FarmJobOutcome::ok() const {
  for (const FarmTaskOutcome& t : tasks)
    if (t.state != TaskState::Completed) return false;
  return true;
}

std::string shellQuote(const std::string& text) {
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::unique_ptr<FarmBackend> makeLocalBackend() { return std::make_unique<LocalBackend>(); }

}  // namespace skg
