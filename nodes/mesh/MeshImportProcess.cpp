#include "MeshImportProcess.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "MeshFile.h"
#include "graph_runtime/BinaryIO.h"
#include "graph_runtime/CostLimits.h"
#include "graph_runtime/InstallLayout.h"

extern char** environ;

namespace skg {
namespace {

constexpr char kMagic[8] = {'S', 'K', 'G', 'M', 'E', 'S', 'H', '1'};
constexpr std::size_t kMaxErrorBytes = 64 * 1024;

// Closes a descriptor once, on every path out.
struct Fd {
  int fd = -1;
  ~Fd() { reset(); }
  void reset() {
    if (fd >= 0) ::close(fd);
    fd = -1;
  }
};

// Kills and reaps the child on every path out that did not reap it.
struct Child {
  pid_t pid = -1;
  ~Child() {
    if (pid > 0) {
      ::kill(pid, SIGKILL);
      int status = 0;
      while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
    }
  }
};

std::string signalText(int sig) {
  const char* name = ::strsignal(sig);
  return "signal " + std::to_string(sig) + (name ? std::string(" (") + name + ")" : std::string());
}

}  // namespace

std::filesystem::path meshImporterPath() {
  namespace fs = std::filesystem;
  std::error_code ec;
  auto usable = [&ec](const fs::path& p) { return !p.empty() && fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0; };
  if (const char* env = std::getenv("SKINGRAPH_MESH_IMPORTER"); env && *env) return usable(env) ? fs::path(env) : fs::path();
  const fs::path self = executablePath();
  if (!self.empty() && usable(self.parent_path() / "skingraph-mesh-import")) return self.parent_path() / "skingraph-mesh-import";
#ifdef SKINGRAPH_MESH_IMPORTER_BUILD_PATH
  if (usable(SKINGRAPH_MESH_IMPORTER_BUILD_PATH)) return SKINGRAPH_MESH_IMPORTER_BUILD_PATH;
#endif
  return {};
}

void writeImportedMesh(int fd, const MeshData& mesh) {
  BinaryWriter w;
  w.bytes(kMagic, sizeof kMagic);
  MeshValue(mesh).write(w);
  const auto& b = w.buffer();
  std::size_t done = 0;
  while (done < b.size()) {
    const ssize_t n = ::write(fd, b.data() + done, b.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error(std::string("cannot write the mesh to the caller: ") + std::strerror(errno));
    done += static_cast<std::size_t>(n);
  }
}

MeshData importMeshInChildProcess(const std::filesystem::path& importer, const std::filesystem::path& mesh, const MeshLoadOptions& o,
                                  const MeshImportLimits& limits) {
  const std::string name = mesh.string();
  int out[2], err[2];
  if (::pipe2(out, O_CLOEXEC) != 0) throw std::runtime_error(name + ": cannot start the mesh importer (" + std::strerror(errno) + ")");
  Fd outRead{out[0]}, outWrite{out[1]};
  if (::pipe2(err, O_CLOEXEC) != 0) throw std::runtime_error(name + ": cannot start the mesh importer (" + std::strerror(errno) + ")");
  Fd errRead{err[0]}, errWrite{err[1]};

  const std::vector<std::string> args = {importer.string(), name, std::to_string(o.uvSet), std::to_string(o.scale),
                                         o.centre ? "1" : "0", o.flipV ? "1" : "0"};
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, outWrite.fd, STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, errWrite.fd, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  Child child;
  const int rc = ::posix_spawn(&child.pid, importer.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    child.pid = -1;
    throw std::runtime_error(name + ": cannot start the mesh importer " + importer.string() + " (" + std::strerror(rc) + ")");
  }
  outWrite.reset();
  errWrite.reset();

  const double maxBytes = limits.maxBytes > 0 ? limits.maxBytes : defaultMaxBytes();
  std::vector<unsigned char> reply;
  std::string errors;
  const auto start = std::chrono::steady_clock::now();
  bool outOpen = true, errOpen = true;
  unsigned char buf[1 << 16];
  while (outOpen || errOpen) {
    pollfd fds[2] = {{outOpen ? outRead.fd : -1, POLLIN, 0}, {errOpen ? errRead.fd : -1, POLLIN, 0}};
    const int ready = ::poll(fds, 2, 50);
    if (limits.poll) limits.poll();  // may throw: the Child guard kills the importer
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (seconds > limits.maxSeconds)
      throw std::runtime_error(name + ": the mesh importer took over " + formatSeconds(limits.maxSeconds) +
                               " (--max-seconds) and was stopped: the file is too large or damaged");
    if (ready < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(name + ": reading the mesh importer's reply failed (" + std::strerror(errno) + ")");
    }
    for (int i = 0; i < 2; ++i) {
      if (!(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t n = ::read(fds[i].fd, buf, sizeof buf);
      if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
      if (n <= 0) {
        (i == 0 ? outOpen : errOpen) = false;
        continue;
      }
      if (i == 0) {
        if (double(reply.size()) + double(n) > maxBytes)
          throw std::runtime_error(name + ": the mesh needs over " + formatBytes(maxBytes) + " (--max-memory-gb)");
        reply.insert(reply.end(), buf, buf + n);
      } else if (errors.size() < kMaxErrorBytes) {
        errors.append(reinterpret_cast<const char*>(buf), static_cast<std::size_t>(n));
      }
    }
  }
  int status = 0;
  while (::waitpid(child.pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error(name + ": lost the mesh importer (" + std::strerror(errno) + ")");
  }
  child.pid = -1;
  while (!errors.empty() && (errors.back() == '\n' || errors.back() == '\r')) errors.pop_back();
  if (WIFSIGNALED(status))
    throw std::runtime_error(name + ": the mesh importer (Assimp) crashed on this file with " + signalText(WTERMSIG(status)) +
                             ": the file is damaged or in a form Assimp cannot read; SkinGraph itself is unaffected");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(errors.empty() ? name + ": the mesh importer failed (exit " + std::to_string(WEXITSTATUS(status)) + ")" : errors);
  if (reply.size() < sizeof kMagic || std::memcmp(reply.data(), kMagic, sizeof kMagic) != 0)
    throw std::runtime_error(name + ": the mesh importer's reply is not a mesh");
  try {
    BinaryReader r(reply.data() + sizeof kMagic, reply.size() - sizeof kMagic);
    const auto value = std::dynamic_pointer_cast<const MeshValue>(MeshValue::read(r));
    if (!value) throw std::runtime_error("not a mesh");
    return value->mesh();
  } catch (const std::exception& e) {
    throw std::runtime_error(name + ": the mesh importer's reply is damaged (" + e.what() + ")");
  }
}

}  // namespace skg
