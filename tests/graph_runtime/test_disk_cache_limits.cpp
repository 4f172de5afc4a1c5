// The disk cache's size limit, the sink ledger and content fingerprints
// (DiskCache.h, SinkLedger.h, NodeHash.h).
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>

#include "graph_runtime/Runtime.h"
#include "support/TestNodes.h"
#include "support/TestPaths.h"

using namespace skg;
namespace fs = std::filesystem;

namespace {

Hash128 key(int i) {
  Hasher h;
  h.append(static_cast<std::uint64_t>(i));
  return h.finish();
}

// One entry of about 64 KiB whose pixels say which key it is.
CachedResult entryFor(int i) {
  CachedResult r;
  r.outputs.push_back(std::make_shared<ImageValue>(cv::Mat(64, 256, CV_32FC1, cv::Scalar(float(i)))));
  return r;
}

bool holds(const CachedResultPtr& r, int i) {
  if (!r || r->outputs.size() != 1) return false;
  const cv::Mat& m = std::static_pointer_cast<const ImageValue>(r->outputs[0])->image();
  double lo, hi;
  cv::minMaxLoc(m, &lo, &hi);
  return m.rows == 64 && m.cols == 256 && lo == i && hi == i;
}

std::uint64_t folderBytes(const fs::path& dir) {
  std::uint64_t total = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) total += e.file_size();
  return total;
}

// File times are coarse (a few ms): operations whose order eviction must see
// are spaced further apart.
void tick() { std::this_thread::sleep_for(std::chrono::milliseconds(12)); }

}  // namespace

TEST(DiskCacheLimit, EvictsTheLeastRecentlyUsedEntriesFirst) {
  test::TempDir dir;
  const std::uint64_t entryBytes = 64 * 256 * 4;
  const std::uint64_t limit = 10 * entryBytes + entryBytes / 2;  // room for ten
  DiskCache disk(dir.path(), limit);
  for (int i = 0; i < 30; ++i) {
    disk.store(key(i), entryFor(i));
    tick();
    ASSERT_TRUE(holds(disk.load(key(0)), 0)) << "entry 0 is used after every store and must stay, store " << i;
    tick();
    EXPECT_LE(folderBytes(dir.path()), limit) << "after store " << i;
  }
  // What survives: entry 0 (always in use) and the most recent stores.
  EXPECT_TRUE(holds(disk.load(key(29)), 29));
  EXPECT_TRUE(holds(disk.load(key(28)), 28));
  for (int i = 1; i < 15; ++i) EXPECT_FALSE(disk.load(key(i))) << "entry " << i << " is among the least recently used";
  const DiskCache::EvictionStats s = disk.evictTo(0);
  EXPECT_GT(s.filesRemoved, 0u);
  EXPECT_EQ(s.bytesAfter, 0u);
  EXPECT_EQ(folderBytes(dir.path()), 0u);
}

TEST(DiskCacheLimit, ProcessesSharingTheFolderNeverReadAWrongEntryAndStayNearTheLimit) {
  test::TempDir dir;
  const std::uint64_t entryBytes = 64 * 256 * 4;
  const std::uint64_t limit = 12 * entryBytes;
  constexpr int kWriters = 3, kStores = 40;
  std::vector<pid_t> children;
  for (int w = 0; w < kWriters; ++w) {
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      // A separate process with its own DiskCache, as each cook on a farm has.
      int bad = 0;
      DiskCache disk(dir.path(), limit);
      for (int i = 0; i < kStores; ++i) {
        const int k = (i * kWriters + w) % 25;  // writers overlap on keys
        disk.store(key(k), entryFor(k));
        for (int j = 0; j < 25; j += 3) {
          const CachedResultPtr r = disk.load(key(j));
          if (r && !holds(r, j)) ++bad;  // absent is fine, wrong never
        }
      }
      _exit(bad == 0 ? 0 : 1);
    }
    children.push_back(pid);
  }
  for (pid_t pid : children) {
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0) << "a writer read an entry that did not hold its key's value";
  }
  // Each writer may be a tenth of the limit past its last scan (DiskCache.h).
  EXPECT_LE(folderBytes(dir.path()), limit + kWriters * (limit / 10 + entryBytes));
  for (const auto& e : fs::recursive_directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename().string().find(".tmp-skg-"), std::string::npos) << "left behind: " << e.path();
  DiskCache after(dir.path(), limit);
  after.evict();
  EXPECT_LE(folderBytes(dir.path()), limit);
  int valid = 0;
  for (int k = 0; k < 25; ++k)
    if (const CachedResultPtr r = after.load(key(k))) valid += holds(r, k) ? 1 : -100;
  EXPECT_GT(valid, 0);
}

TEST(SinkLedger, ASinkIsUpToDateOnlyWhileItsFilesAreUnchanged) {
  test::TempDir dir;
  const SinkLedger ledger(dir / "sinks");
  const fs::path out = dir / "out.txt";
  test::writeBytes(out, "written");
  EXPECT_FALSE(ledger.upToDate(key(1)));
  ledger.record(key(1), {{out.string()}, nlohmann::json{{"hist_l1", 0.25}}});
  const std::optional<SinkRecord> r = ledger.upToDate(key(1));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->files, std::vector<std::string>{out.string()});
  EXPECT_EQ(r->report["hist_l1"], 0.25);
  EXPECT_FALSE(ledger.upToDate(key(2))) << "another hash";

  fs::last_write_time(out, fs::last_write_time(out) + std::chrono::seconds(1));
  EXPECT_FALSE(ledger.upToDate(key(1))) << "a touched file";
  ledger.record(key(1), {{out.string()}, nullptr});
  ASSERT_TRUE(ledger.upToDate(key(1)));
  fs::remove(out);
  EXPECT_FALSE(ledger.upToDate(key(1))) << "a deleted file";

  test::writeBytes(out, "written");
  ledger.record(key(3), {{out.string()}, nullptr});
  for (const std::string bad : {"", "{", "[]", R"({"version":1,"hash":"x","files":[]})",
                                R"({"version":1,"files":[{"path":7}]})"}) {
    test::writeBytes(ledger.recordPath(key(3)), bad);
    EXPECT_FALSE(ledger.upToDate(key(3))) << "a malformed record is no record: " << bad;
  }
}

TEST(SinkLedger, AnUnchangedSinkIsNotCookedAgainAndNeedsNothingUpstream) {
  NodeRegistry registry;
  test::registerTestNodes(registry);
  test::TempDir dir;
  Graph g(registry);
  g.addNode("Constant", "c");
  g.addNode("Scale", "s");
  g.addNode("Sink", "out");
  g.connect("c.out", "s.in");
  g.connect("s.out", "out.in");
  CookOptions options;
  options.outputs.root = dir / "out";
  fs::create_directories(options.outputs.root);
  options.skipUpToDateSinks = true;
  DiskCache disk(dir / "cache");
  {
    MemoryCache mem(1 << 20);
    const CookResult r = Evaluator(mem, &disk).cook(g, {"out"}, options);
    ASSERT_TRUE(r.ok);
    EXPECT_EQ(r.computed, 3);
  }
  const fs::path file = dir / "out" / "sink.txt";
  ASSERT_TRUE(fs::exists(file));
  const auto written = fs::last_write_time(file);
  test::computeLog().clear();
  {
    MemoryCache mem(1 << 20);  // a new process
    const CookResult r = Evaluator(mem, &disk).cook(g, {"out"}, options);
    ASSERT_TRUE(r.ok);
    EXPECT_EQ(test::computeLog().total(), 0);
    EXPECT_EQ(r.upToDate, 1);
    EXPECT_EQ(r.nodes.at("out").source, ResultSource::UpToDate);
    EXPECT_EQ(r.nodes.at("out").filesWritten, std::vector<std::string>{file.string()});
    EXPECT_EQ(r.nodes.count("s"), 0u) << "nothing upstream of an up-to-date sink is visited";
    EXPECT_EQ(fs::last_write_time(file), written) << "the file is not rewritten";
  }
  {
    CookOptions force = options;
    force.skipUpToDateSinks = false;  // --force
    MemoryCache mem(1 << 20);
    const CookResult r = Evaluator(mem, &disk).cook(g, {"out"}, force);
    EXPECT_EQ(r.nodes.at("out").source, ResultSource::Computed);
    EXPECT_EQ(r.nodes.at("s").source, ResultSource::DiskCache);
  }
  fs::remove(file);
  {
    MemoryCache mem(1 << 20);
    const CookResult r = Evaluator(mem, &disk).cook(g, {"out"}, options);
    EXPECT_EQ(r.nodes.at("out").source, ResultSource::Computed) << "a deleted output is written again";
    EXPECT_TRUE(fs::exists(file));
  }
  g.setParamJson("s", "gain", 5.0);
  {
    MemoryCache mem(1 << 20);
    const CookResult r = Evaluator(mem, &disk).cook(g, {"out"}, options);
    EXPECT_EQ(r.nodes.at("out").source, ResultSource::Computed) << "an upstream edit changes the sink's hash";
    EXPECT_EQ(test::readText(file), "5\n");
  }
}

TEST(FileFingerprint, ContentModeIgnoresWhereTheFileIsMounted) {
  NodeRegistry registry;
  NodeTypeInfo t;
  t.name = "ReadsFile";
  t.kernel = std::make_shared<FunctionKernel>([](ComputeContext&) {});
  t.params = {ParamSpec::file("path", "data.txt", FileRole::Read, ""), ParamSpec::file("dir", "", FileRole::ReadFolder, "")};
  registry.add(t);
  test::TempDir a, b;
  for (const test::TempDir* d : {&a, &b}) {
    fs::create_directories(d->path() / "photos");
    test::writeBytes(d->path() / "data.txt", "same bytes");
    test::writeBytes(d->path() / "photos" / "p0.png", "pixels");
  }
  fs::last_write_time(b / "data.txt", fs::last_write_time(b / "data.txt") - std::chrono::hours(5));
  auto hashIn = [&](const test::TempDir& d, FingerprintMode mode, const std::string& path) {
    Graph g(registry);
    g.baseDir = d.path();
    g.addNode("ReadsFile", "r");
    g.setParamJson("r", "path", path);
    g.setParamJson("r", "dir", (d.path() / "photos").string());  // absolute, as --set makes it
    MemoryCache mem(1 << 20);
    return Evaluator(mem).hashOf(g, "r", mode);
  };
  EXPECT_NE(hashIn(a, FingerprintMode::Stat, "data.txt"), hashIn(b, FingerprintMode::Stat, "data.txt"));
  EXPECT_EQ(hashIn(a, FingerprintMode::Content, "data.txt"), hashIn(b, FingerprintMode::Content, "data.txt"));
  EXPECT_EQ(hashIn(a, FingerprintMode::Content, "data.txt"), hashIn(b, FingerprintMode::Content, (b / "data.txt").string()));
  const Hash128 before = hashIn(b, FingerprintMode::Content, "data.txt");
  test::writeBytes(b / "photos" / "p0.png", "pixelz");
  EXPECT_NE(hashIn(b, FingerprintMode::Content, "data.txt"), before) << "a changed file in a folder input";
  test::writeBytes(b / "photos" / "p0.png", "pixels");
  test::writeBytes(b / "data.txt", "other bytes");
  EXPECT_NE(hashIn(b, FingerprintMode::Content, "data.txt"), before);
}
