// AtomicFile: unique temporaries, whole files only, links and modes kept,
// files of another kind refused, stale temporaries swept.
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <thread>

#include <gtest/gtest.h>

#include "graph_runtime/AtomicFile.h"
#include "graph_runtime/TemporaryRegistry.h"
#include "support/TestPaths.h"

using namespace skg;
namespace fs = std::filesystem;

namespace {

std::vector<std::string> temporariesIn(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& e : fs::directory_iterator(dir))
    if (isSkinGraphTemporaryName(e.path().filename().string())) found.push_back(e.path().filename().string());
  return found;
}

unsigned modeOf(const fs::path& p) {
  struct stat st {};
  EXPECT_EQ(::stat(p.c_str(), &st), 0);
  return st.st_mode & 07777;
}

// A PID that is certainly not running: a child that has exited and been reaped.
pid_t deadPid() {
  const pid_t child = fork();
  if (child == 0) _exit(0);
  int status = 0;
  waitpid(child, &status, 0);
  return child;
}

std::string hostTagForTest() {
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  std::string s;
  for (const char* p = host; *p && s.size() < 32; ++p) s.push_back(std::isalnum(static_cast<unsigned char>(*p)) ? *p : '_');
  return s.empty() ? "host" : s;
}

}  // namespace

TEST(AtomicFile, ThreadsWritingOnePathAlwaysLeaveOneWholeFile) {
  test::TempDir dir;
  const fs::path path = dir / "shared.txt";
  const std::string a(200000, 'a'), b(300000, 'b');
  for (int round = 0; round < 20; ++round) {
    std::thread ta([&] { writeFileAtomically(path, a); });
    std::thread tb([&] { writeFileAtomically(path, b); });
    ta.join();
    tb.join();
    const std::string got = test::readText(path);
    EXPECT_TRUE(got == a || got == b) << "round " << round << ": a mix of " << got.size() << " bytes";
  }
  EXPECT_TRUE(temporariesIn(dir.path()).empty());
}

TEST(AtomicFile, AnUncommittedWriteLeavesNothingAndThePreviousFileUnchanged) {
  test::TempDir dir;
  const fs::path path = dir / "keep.json";
  writeFileAtomically(path, "{\"old\": true}\n");
  {
    AtomicFile f(path);
    f.write("{\"new\":");
    EXPECT_TRUE(fs::exists(f.temporaryPath()));
    EXPECT_EQ(f.temporaryPath().parent_path(), path.parent_path()) << "beside the target: the rename stays on one file system";
    EXPECT_EQ(f.temporaryPath().extension(), ".json") << "the extension is kept for writers that pick a format by it";
    EXPECT_EQ(openTemporaryCount(), 1);
  }  // destroyed without commit(), as when the writer throws
  EXPECT_EQ(test::readText(path), "{\"old\": true}\n");
  EXPECT_TRUE(temporariesIn(dir.path()).empty());
  EXPECT_EQ(openTemporaryCount(), 0);
}

TEST(AtomicFile, TwoWritesNeverShareATemporary) {
  test::TempDir dir;
  AtomicFile one(dir / "x.png"), two(dir / "x.png");
  EXPECT_NE(one.temporaryPath(), two.temporaryPath());
  EXPECT_EQ(temporariesIn(dir.path()).size(), 2u);
}

TEST(AtomicFile, WritingThroughALinkReplacesItsTargetAndKeepsTheLink) {
  test::TempDir dir;
  fs::create_directories(dir / "library");
  writeFileAtomically(dir / "library" / "face.txt", "old\n");
  fs::create_symlink("library/face.txt", dir / "face.txt");
  writeFileAtomically(dir / "face.txt", "new\n");
  EXPECT_TRUE(fs::is_symlink(dir / "face.txt"));
  EXPECT_EQ(fs::read_symlink(dir / "face.txt"), "library/face.txt");
  EXPECT_EQ(test::readText(dir / "library" / "face.txt"), "new\n");
  // A dangling link: its target is created, the link stays.
  fs::create_symlink("library/later.txt", dir / "later.txt");
  writeFileAtomically(dir / "later.txt", "made\n");
  EXPECT_TRUE(fs::is_symlink(dir / "later.txt"));
  EXPECT_EQ(test::readText(dir / "library" / "later.txt"), "made\n");
  // A loop of links is refused, not followed forever.
  fs::create_symlink("loop_b", dir / "loop_a");
  fs::create_symlink("loop_a", dir / "loop_b");
  EXPECT_THROW(writeFileAtomically(dir / "loop_a", "x"), std::runtime_error);
}

TEST(AtomicFile, AReplacedFileKeepsItsModeAndANewOneFollowsTheUmask) {
  test::TempDir dir;
  const fs::path secret = dir / "secret.json";
  writeFileAtomically(secret, "{}\n");
  ASSERT_EQ(::chmod(secret.c_str(), 0600), 0);
  writeFileAtomically(secret, "{\"a\": 1}\n");
  EXPECT_EQ(modeOf(secret), 0600u);
  ASSERT_EQ(::chmod(secret.c_str(), 0640), 0);
  writeFileAtomically(secret, "{\"a\": 2}\n");
  EXPECT_EQ(modeOf(secret), 0640u);
  const mode_t mask = ::umask(027);  // no other thread creates files in this test
  writeFileAtomically(dir / "fresh.json", "{}\n");
  ::umask(mask);
  EXPECT_EQ(modeOf(dir / "fresh.json"), 0640u) << "0666 less the umask, not mkstemp's 0600";
}

TEST(AtomicFile, AReplacedFileKeepsItsOwner) {
  if (::geteuid() != 0) GTEST_SKIP() << "giving a file to another user needs root";
  test::TempDir dir;
  const fs::path shared = dir / "shared.json";
  writeFileAtomically(shared, "{}\n");
  ASSERT_EQ(::chown(shared.c_str(), 4321, 8765), 0);
  writeFileAtomically(shared, "{\"b\": 1}\n");
  struct stat st {};
  ASSERT_EQ(::stat(shared.c_str(), &st), 0);
  EXPECT_EQ(st.st_uid, 4321u);
  EXPECT_EQ(st.st_gid, 8765u);
}

TEST(AtomicFile, AFileOfAnotherKindIsNeverReplaced) {
  test::TempDir dir;
  // A text file where a PNG is to go, a PNG where JSON is to go.
  std::ofstream(dir / "notes.png") << "my notes, not an image\n";
  try {
    writeFileAtomically(dir / "notes.png", std::string("\x89PNG\r\n\x1a\n", 8));
    FAIL() << "replaced a text file with a PNG";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("notes.png"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("holds text, not a PNG image"), std::string::npos) << e.what();
  }
  EXPECT_EQ(test::readText(dir / "notes.png"), "my notes, not an image\n");
  std::ofstream(dir / "stats.json", std::ios::binary) << std::string("\x89PNG\r\n\x1a\n....", 12);
  EXPECT_THROW(writeFileAtomically(dir / "stats.json", "{}\n", {FileKind::Json}), std::runtime_error);
  // A folder, a FIFO: refused at once (a FIFO is never opened, so nothing hangs).
  fs::create_directories(dir / "folder.png");
  EXPECT_THROW(writeFileAtomically(dir / "folder.png", "x"), std::runtime_error);
  ASSERT_EQ(::mkfifo((dir / "pipe.json").c_str(), 0600), 0);
  EXPECT_THROW(writeFileAtomically(dir / "pipe.json", "{}"), std::runtime_error);
  // A writer of no known kind replaces neither text nor a known format.
  std::ofstream(dir / ".profile") << "export A=1\n";
  EXPECT_THROW(writeFileAtomically(dir / ".profile", std::string("\x01\x02", 2)), std::runtime_error);
  std::ofstream(dir / "entry.sgc", std::ios::binary) << std::string("\x01\x02\x00", 3);
  EXPECT_NO_THROW(writeFileAtomically(dir / "entry.sgc", std::string("\x01\x03\x00", 3)));
  // The same kind, or an empty file, is replaced.
  std::ofstream(dir / "empty.png").close();
  EXPECT_NO_THROW(writeFileAtomically(dir / "empty.png", std::string("\x89PNG\r\n\x1a\n", 8)));
  EXPECT_NO_THROW(writeFileAtomically(dir / "empty.png", std::string("\x89PNG\r\n\x1a\nmore", 12)));
  EXPECT_TRUE(temporariesIn(dir.path()).empty());
}

TEST(AtomicFile, KindsAreToldFromTheFirstBytes) {
  EXPECT_EQ(sniffFileKind(std::string("\x89PNG\r\n\x1a\n", 8)), FileKind::Png);
  EXPECT_EQ(sniffFileKind("\xFF\xD8\xFF\xE0"), FileKind::Jpeg);
  EXPECT_EQ(sniffFileKind(std::string("II*\0", 4)), FileKind::Tiff);
  EXPECT_EQ(sniffFileKind(std::string("MM\0*", 4)), FileKind::Tiff);
  EXPECT_EQ(sniffFileKind("\x76\x2F\x31\x01"), FileKind::OpenExr);
  EXPECT_EQ(sniffFileKind("glTF\x02"), FileKind::Glb);
  EXPECT_EQ(sniffFileKind("  \n{\"a\": 1}"), FileKind::Json);
  EXPECT_EQ(sniffFileKind("export PATH=/usr/bin\n"), FileKind::Text);
  EXPECT_EQ(sniffFileKind(std::string("\x01\x02\x00\x03", 4)), FileKind::Unknown);
  EXPECT_EQ(sniffFileKind(""), FileKind::Any);
  EXPECT_EQ(fileKindForExtension("a/B.EXR"), FileKind::OpenExr);
  EXPECT_EQ(fileKindForExtension("x.tiff"), FileKind::Tiff);
  EXPECT_EQ(fileKindForExtension("x.sgc"), FileKind::Any);
  EXPECT_EQ(fileKindForExtension(".bashrc"), FileKind::Any) << "a dot-file has no extension";
}

TEST(AtomicFile, TemporariesOfDeadProcessesAndOldOnesAreSweptByTheNextWriteThere) {
  test::TempDir dir;
  const std::string host = hostTagForTest();
  const fs::path dead = dir / (".face.tmp-skg-" + host + "-" + std::to_string(deadPid()) + "-0-00000000.exr");
  const fs::path old = dir / (".face.tmp-skg-otherhost-1-0-00000000.exr");
  const fs::path live = dir / (".face.tmp-skg-" + host + "-" + std::to_string(::getpid()) + "-999-00000000.exr");
  const fs::path foreignFresh = dir / (".face.tmp-skg-otherhost-2-0-00000000.exr");
  for (const auto& p : {dead, old, live, foreignFresh}) std::ofstream(p) << "partial";
  fs::last_write_time(old, fs::file_time_type::clock::now() - std::chrono::hours(2));
  std::ofstream(dir / "unrelated.tmp") << "not ours";
  writeFileAtomically(dir / "face.txt", "whole\n");
  EXPECT_FALSE(fs::exists(dead)) << "its process is gone";
  EXPECT_FALSE(fs::exists(old)) << "older than an hour";
  EXPECT_TRUE(fs::exists(live)) << "this process is running";
  EXPECT_TRUE(fs::exists(foreignFresh)) << "another host's, and recent: its writer may still be at work";
  EXPECT_TRUE(fs::exists(dir / "unrelated.tmp")) << "only SkinGraph's own temporaries are touched";
}

TEST(AtomicFile, AForkedChildSweepsOnItsFirstWriteThoughItsParentJustDid) {
  // The once-a-minute throttle is per process; a forked child inherits the
  // parent's memory but is the next process to write there.
  test::TempDir dir;
  writeFileAtomically(dir / "a.txt", "parent\n");  // the parent's sweep of this folder
  const fs::path stale = dir / (".a.tmp-skg-" + hostTagForTest() + "-" + std::to_string(deadPid()) + "-0-00000000.txt");
  std::ofstream(stale) << "left by a killed writer";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    writeFileAtomically(dir / "a.txt", "child\n");
    _exit(0);
  }
  int status = 0;
  waitpid(child, &status, 0);
  EXPECT_EQ(test::readText(dir / "a.txt"), "child\n");
  EXPECT_FALSE(fs::exists(stale));
}

TEST(AtomicFile, ErrorsNameTheFileAndCarryTheSystemsReason) {
  test::TempDir dir;
  std::ofstream(dir / "plain") << "a file, not a folder";
  try {
    writeFileAtomically(dir / "plain" / "x.json", "{}");
    FAIL();
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("x.json"), std::string::npos) << m;
    EXPECT_NE(m.find("Not a directory"), std::string::npos) << m;
    EXPECT_EQ(m.find("Success"), std::string::npos) << m;
  }
  try {
    writeFileAtomically("/proc/skingraph-cannot-write-here.json", "{}");
    FAIL();
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("skingraph-cannot-write-here.json"), std::string::npos) << m;
    EXPECT_EQ(m.find("Success"), std::string::npos) << m;
  }
}

TEST(AtomicFile, TheSignalPathRemovesOpenTemporaries) {
  test::TempDir dir;
  AtomicFile f(dir / "a.exr");
  ASSERT_TRUE(fs::exists(f.temporaryPath()));
  EXPECT_EQ(removeOpenTemporaries(), 1);
  EXPECT_FALSE(fs::exists(f.temporaryPath()));
}
