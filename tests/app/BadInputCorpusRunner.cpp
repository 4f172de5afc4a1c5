#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include "BadInputCorpus.h"
#include "graph_runtime/AtomicFile.h"
#include "support/TestPaths.h"

namespace skg::test {
namespace fs = std::filesystem;

namespace {

struct Running {
  const BadInputCase* c = nullptr;
  pid_t pid = -1;
  fs::path out, log;
  std::chrono::steady_clock::time_point started;
};

pid_t spawnCase(const BadInputCase& c, const fs::path& out, const fs::path& log) {
  // The runner's options first, so that a case ending in a flag without its
  // value really ends there.
  std::vector<std::string> args{"--output-dir", out.string(), "--quiet"};
  args.insert(args.end(), c.args.begin(), c.args.end());
  return spawnCook(args, log);
}

// Regular files (final outputs or temporaries) anywhere under `dir`.
std::vector<std::string> filesUnder(const fs::path& dir) {
  std::vector<std::string> found;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    if (it->is_regular_file(ec)) found.push_back(it->path().filename().string());
  return found;
}

std::string oneLine(std::string s) {
  for (char& ch : s)
    if (ch == '\n') ch = ' ';
  return s.size() > 300 ? s.substr(0, 300) + "..." : s;
}

void judge(const Running& r, int status, bool hung, CorpusTally& t) {
  const BadInputCase& c = *r.c;
  const std::string output = readText(r.log);
  auto fail = [&](int& counter, const std::string& why) {
    ++counter;
    t.failures.push_back(c.name + ": " + why + " | " + oneLine(output));
  };
  ++t.tried;
  if (hung) return fail(t.hung, "still running after the time limit (killed)");
  if (WIFSIGNALED(status)) return fail(t.crashed, "killed by signal " + std::to_string(WTERMSIG(status)));
  // In the sanitize preset the cook is instrumented: a report is a finding
  // whatever the exit code (a leak found at exit can leave the expected 1).
  if (output.find("LeakSanitizer: detected memory leaks") != std::string::npos) return fail(t.leaked, "leaked");
  if (output.find("ERROR: AddressSanitizer") != std::string::npos || output.find(": runtime error: ") != std::string::npos)
    return fail(t.crashed, "sanitizer report");
  const int code = WEXITSTATUS(status);
  if (code == 0) return fail(t.accepted, "accepted (exit 0)");
  if (code != 1 && code != 2) return fail(t.crashed, "exit " + std::to_string(code));
  if (code != c.exitCode) return fail(t.wrongExit, "exit " + std::to_string(code) + ", expected " + std::to_string(c.exitCode));
  for (const std::string& part : c.culprit)
    if (output.find(part) == std::string::npos) return fail(t.unnamed, "the message does not name '" + part + "'");
  if (const auto files = filesUnder(r.out); !files.empty()) return fail(t.wrote, "wrote " + files.front());
  ++t.clean;
}

}  // namespace

std::string CorpusTally::summary(const std::string& category) const {
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "%-13s tried %3d  clean error %3d  crash %d  hang %d  leak %d  accepted %d  wrong exit %d  "
                "culprit unnamed %d  wrote output %d  process left %d",
                category.c_str(), tried, clean, crashed, hung, leaked, accepted, wrongExit, unnamed, wrote, leftBehind);
  return buf;
}

CorpusTally runCorpus(const std::vector<BadInputCase>& cases, const fs::path& work, double timeoutSeconds) {
  // Orphans of our children become ours: a cook that left a process behind
  // shows up in waitpid(-1) below.
  ::prctl(PR_SET_CHILD_SUBREAPER, 1);
  fs::create_directories(work);
  CorpusTally tally;
  std::vector<Running> running;
  std::size_t next = 0;
  constexpr std::size_t kParallel = 2;
  while (next < cases.size() || !running.empty()) {
    while (running.size() < kParallel && next < cases.size()) {
      Running r;
      r.c = &cases[next];
      r.out = work / ("out" + std::to_string(next));
      r.log = work / ("log" + std::to_string(next) + ".txt");
      r.started = std::chrono::steady_clock::now();
      r.pid = spawnCase(*r.c, r.out, r.log);
      ++next;
      if (r.pid < 0) {
        ++tally.tried;
        ++tally.crashed;
        tally.failures.push_back(r.c->name + ": could not start skingraph-cook");
        continue;
      }
      running.push_back(r);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    for (auto it = running.begin(); it != running.end();) {
      int status = 0;
      const pid_t done = ::waitpid(it->pid, &status, WNOHANG);
      const bool late = std::chrono::duration<double>(std::chrono::steady_clock::now() - it->started).count() > timeoutSeconds;
      if (done == 0 && !late) {
        ++it;
        continue;
      }
      if (done == 0) {
        ::kill(it->pid, SIGKILL);
        ::waitpid(it->pid, &status, 0);
      }
      judge(*it, status, done == 0, tally);
      it = running.erase(it);
    }
  }
  // Anything still ours is a process a cook left behind: exited (a zombie
  // reparented to us) or still running (waitpid answers 0).
  for (int status = 0;;) {
    const pid_t left = ::waitpid(-1, &status, WNOHANG);
    if (left < 0) break;  // ECHILD: no child at all
    ++tally.leftBehind;
    tally.failures.push_back(left > 0 ? "a process (pid " + std::to_string(left) + ") was left behind and has exited"
                                      : std::string("a process a cook started is still running"));
    if (left == 0) break;
  }
  return tally;
}

}  // namespace skg::test
