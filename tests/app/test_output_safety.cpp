// skingraph-cook's outputs under stress and attack: sinks racing on one path,
// graphs writing outside their folder, truncated inputs, unwritable or
// non-UTF-8 reports, kills and signals mid-save, links and modes, and
// byte-identical re-cooks. Real executable, real files, real processes.
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "graph_runtime/AtomicFile.h"
#include "io/ImageFile.h"
#include "support/TestPaths.h"

using namespace skg;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

std::string moldGraph(int size, int seed, const std::string& out) {
  return R"({"format":"skingraph","version":2,"nodes":[
    {"id":"mold","type":"VirtualMold","params":{"size":)" + std::to_string(size) + R"(,"seed":)" + std::to_string(seed) + R"(}},
    {"id":"save","type":"SaveImage","params":{"path":")" + out + R"(","bit_depth":"float"}}],
   "links":[{"from":"mold.normals","to":"save.image"}]})";
}

std::vector<std::string> temporariesUnder(const fs::path& dir) {
  std::vector<std::string> found;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    if (isSkinGraphTemporaryName(it->path().filename().string())) found.push_back(it->path().string());
  return found;
}

// skingraph-cook started in the background (its own PID, for signals).
struct BackgroundCook {
  pid_t pid = -1;
  explicit BackgroundCook(const std::vector<std::string>& args, const fs::path& log) : pid(test::spawnCook(args, log)) {
    EXPECT_GT(pid, 0) << "skingraph-cook could not be started";
  }
  // The exit code, or 128 + the signal that ended it.
  int wait() {
    int status = 0;
    waitpid(pid, &status, 0);
    pid = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  ~BackgroundCook() {
    if (pid > 0) {
      kill(pid, SIGKILL);
      wait();
    }
  }
};

struct OutputSafety : ::testing::Test {
  void writeGraph(const std::string& name, const std::string& text) { std::ofstream(dir / name) << text; }
  test::CommandResult cook(const std::string& args) { return test::runCommand(test::cookExecutable().string() + " " + args); }
  std::string d(const std::string& name) const { return "'" + (dir / name).string() + "'"; }
  test::TempDir dir;
};

}  // namespace

TEST_F(OutputSafety, SinksSharingOnePathAreRefusedBeforeAnythingIsWritten) {
  writeGraph("g.json", R"({"format":"skingraph","version":2,"nodes":[
    {"id":"mold","type":"VirtualMold","params":{"size":64}},
    {"id":"save_a","type":"SaveImage","params":{"path":"face.png"}},
    {"id":"save_b","type":"SaveImage","params":{"path":"maps/../face.png"}}],
   "links":[{"from":"mold.normals","to":"save_a.image"},{"from":"mold.normals","to":"save_b.image"}]})");
  const auto r = cook(d("g.json") + " --output-dir " + d("out") + " --report " + d("report.json"));
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("'save_a'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("'save_b'"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out" / "face.png"));
  const json report = json::parse(test::readText(dir / "report.json"));
  EXPECT_EQ(report["exit_code"], 2);
  EXPECT_NE(report["error"].get<std::string>().find("both write"), std::string::npos);
}

TEST_F(OutputSafety, ParallelCooksOfOnePathAlwaysLeaveOneWholeFile) {
  writeGraph("a.json", moldGraph(256, 1, "face.exr"));
  writeGraph("b.json", moldGraph(256, 2, "face.exr"));
  ASSERT_EQ(cook(d("a.json") + " --quiet --output-dir " + d("ref_a")).exitCode, 0);
  ASSERT_EQ(cook(d("b.json") + " --quiet --output-dir " + d("ref_b")).exitCode, 0);
  const std::string a = test::readText(dir / "ref_a" / "face.exr"), b = test::readText(dir / "ref_b" / "face.exr");
  ASSERT_NE(a, b);
  const std::string common = " --quiet --threads 1 --output-dir " + d("shared");
  int sawA = 0, sawB = 0;
  for (int round = 0; round < 50; ++round) {
    const auto r = test::runCommand("(" + test::cookExecutable().string() + " " + d("a.json") + common + ") & (" +
                                    test::cookExecutable().string() + " " + d("b.json") + common + "); s=$?; wait $! || s=1; exit $s");
    ASSERT_EQ(r.exitCode, 0) << "round " << round << ": " << r.output;
    const std::string got = test::readText(dir / "shared" / "face.exr");
    ASSERT_TRUE(got == a || got == b) << "round " << round << ": the file matches neither cook (" << got.size() << " bytes)";
    (got == a ? sawA : sawB)++;
  }
  EXPECT_TRUE(temporariesUnder(dir.path()).empty());
  std::cout << "last complete file won: cook a " << sawA << " times, cook b " << sawB << " times\n";
}

TEST_F(OutputSafety, OutputPathsThatLeaveTheOutputFolderAreRefusedUnlessTheUserAllowsIt) {
  const std::string victim = (dir / "home" / ".bashrc").string();
  fs::create_directories(dir / "home");
  std::ofstream(victim) << "export PATH=/usr/bin\n";
  writeGraph("abs.json", moldGraph(32, 1, victim));
  writeGraph("up.json", moldGraph(32, 1, "../../escaped.exr"));
  auto r = cook(d("abs.json") + " --output-dir " + d("out"));
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("absolute path outside the output folder"), std::string::npos) << r.output;
  EXPECT_EQ(test::readText(victim), "export PATH=/usr/bin\n");
  r = cook(d("up.json") + " --output-dir " + d("out/deep"));
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("leaves the output folder"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "escaped.exr"));
  // Allowed by the user: the path is written, but a file of another kind is still not replaced.
  r = cook(d("up.json") + " --output-dir " + d("out/deep") + " --allow-outside-output");
  EXPECT_EQ(r.exitCode, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir / "escaped.exr"));
  r = cook(d("abs.json") + " --output-dir " + d("out") + " --allow-outside-output");
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_NE(r.output.find(".bashrc: no image format"), std::string::npos) << r.output;
  writeGraph("abs_exr.json", moldGraph(32, 1, victim + ".exr"));
  std::ofstream(victim + ".exr") << "not an image\n";
  r = cook(d("abs_exr.json") + " --output-dir " + d("out") + " --allow-outside-output");
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_NE(r.output.find("holds text, not an OpenEXR image"), std::string::npos) << r.output;
  EXPECT_EQ(test::readText(victim + ".exr"), "not an image\n");
  EXPECT_EQ(test::readText(victim), "export PATH=/usr/bin\n");
}

TEST_F(OutputSafety, AnExistingFileOfAnotherKindIsNeverReplacedByASink) {
  // TextureStats writing JSON over an image, SaveImage writing a PNG over text.
  const std::string png = std::string("\x89PNG\r\n\x1a\n", 8) + "rest of a picture";
  std::ofstream(dir / "look.json", std::ios::binary) << png;
  std::ofstream(dir / "notes.png") << "shot notes\n";
  writeGraph("stats.json", R"({"format":"skingraph","version":2,"nodes":[
    {"id":"mold","type":"VirtualMold","params":{"size":32}},
    {"id":"stats","type":"TextureStats","params":{"path":"look.json"}}],
   "links":[{"from":"mold.normals","to":"stats.exemplar"},{"from":"mold.normals","to":"stats.texture"}]})");
  auto r = cook(d("stats.json") + " --output-dir " + d(""));
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_NE(r.output.find("look.json: already exists and holds a PNG image, not JSON"), std::string::npos) << r.output;
  EXPECT_EQ(test::readText(dir / "look.json"), png);
  writeGraph("save.json", R"({"format":"skingraph","version":2,"nodes":[
    {"id":"mold","type":"VirtualMold","params":{"size":32}},
    {"id":"save","type":"SaveImage","params":{"path":"notes.png"}}],
   "links":[{"from":"mold.normals","to":"save.image"}]})");
  r = cook(d("save.json") + " --output-dir " + d(""));
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_NE(r.output.find("notes.png: already exists and holds text, not a PNG image"), std::string::npos) << r.output;
  EXPECT_EQ(test::readText(dir / "notes.png"), "shot notes\n");
  EXPECT_TRUE(temporariesUnder(dir.path()).empty());
}

TEST_F(OutputSafety, TruncatedTiffAndJpegInputsAreRefusedWithTheFileNamed) {
  cv::Mat noise(256, 256, CV_32FC3);
  cv::randu(noise, 0.0f, 1.0f);
  writeImageFile(dir / "full.tif", noise, {BitDepth::U16, ColorSpace::Linear, false});
  writeImageFile(dir / "full.jpg", noise, {BitDepth::U8, ColorSpace::Linear, false});
  struct Case {
    std::string name;
    double keep;
  };
  for (const Case& c : {Case{"tif", 0.5}, Case{"tif", 0.95}, Case{"jpg", 0.5}, Case{"jpg", 0.9}}) {
    const std::string bytes = test::readText(dir / ("full." + c.name));
    const std::string cut = "cut_" + std::to_string(int(c.keep * 100)) + "." + c.name;
    std::ofstream(dir / cut, std::ios::binary) << bytes.substr(0, static_cast<std::size_t>(bytes.size() * c.keep));
    writeGraph("g.json", R"({"format":"skingraph","version":2,"nodes":[
      {"id":"load","type":"LoadImage","params":{"path":")" + cut + R"("}},
      {"id":"save","type":"SaveImage","params":{"path":"copy.exr"}}],
     "links":[{"from":"load.image","to":"save.image"}]})");
    const auto r = cook(d("g.json") + " --output-dir " + d("out"));
    EXPECT_EQ(r.exitCode, 1) << cut << ": " << r.output;
    EXPECT_NE(r.output.find(cut), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("truncated or damaged"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "out" / "copy.exr")) << cut;
  }
  // The whole files still load.
  writeGraph("g.json", R"({"format":"skingraph","version":2,"nodes":[
    {"id":"load","type":"LoadImage","params":{"path":"full.jpg"}},
    {"id":"save","type":"SaveImage","params":{"path":"copy.exr"}}],
   "links":[{"from":"load.image","to":"save.image"}]})");
  EXPECT_EQ(cook(d("g.json") + " --output-dir " + d("out")).exitCode, 0);
}

TEST_F(OutputSafety, AReportThatCannotBeWrittenFailsTheCook) {
  writeGraph("g.json", moldGraph(32, 1, "face.exr"));
  std::ofstream(dir / "plain") << "a file where a folder should be";
  auto r = cook(d("g.json") + " --output-dir " + d("out") + " --report " + d("plain/report.json"));
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_NE(r.output.find("cannot write the report"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Not a directory"), std::string::npos) << r.output;
  fs::create_directories(dir / "report_is_a_folder.json");
  r = cook(d("g.json") + " --output-dir " + d("out") + " --report " + d("report_is_a_folder.json"));
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_NE(r.output.find("is a folder"), std::string::npos) << r.output;
}

TEST_F(OutputSafety, ReportsWriteNonUtf8PathsWithEscapes) {
  writeGraph("g.json", moldGraph(32, 1, "face.exr"));
  const std::string outName = "out\xff\xfe";
  const auto r = cook(d("g.json") + " --output-dir " + d(outName) + " --report " + d("report.json"));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir / outName / "face.exr"));
  const json report = json::parse(test::readText(dir / "report.json"));  // valid UTF-8 JSON
  const std::string written = report["files"].at(0).get<std::string>();
  EXPECT_NE(written.find("out\\xff\\xfe"), std::string::npos) << written;
}

TEST_F(OutputSafety, AKillDuringASaveLeavesNoTemporaryAfterTheNextCook) {
  writeGraph("g.json", moldGraph(1024, 3, "face.exr"));
  ASSERT_EQ(cook(d("g.json") + " --quiet --output-dir " + d("out")).exitCode, 0);
  const std::string whole = test::readText(dir / "out" / "face.exr");
  int killedMidSave = 0;
  for (int trial = 0; trial < 5; ++trial) {
    BackgroundCook c({(dir / "g.json").string(), "--quiet", "--output-dir", (dir / "out").string()}, dir / "log.txt");
    // Kill it the moment its temporary appears: in the middle of the save.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (temporariesUnder(dir / "out").empty() && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    kill(c.pid, SIGKILL);
    EXPECT_EQ(c.wait(), 128 + SIGKILL);
    killedMidSave += !temporariesUnder(dir / "out").empty();
    EXPECT_EQ(test::readText(dir / "out" / "face.exr"), whole) << "the previous file is whole after a kill";
    ASSERT_EQ(cook(d("g.json") + " --quiet --output-dir " + d("out")).exitCode, 0);
    EXPECT_TRUE(temporariesUnder(dir / "out").empty()) << "trial " << trial << ": the next cook removes a killed cook's temporary";
    EXPECT_EQ(test::readText(dir / "out" / "face.exr"), whole);
  }
  EXPECT_GE(killedMidSave, 3) << "the kills must land during saves for this test to mean anything";
  std::cout << killedMidSave << " of 5 kills left a temporary; the next cook removed every one\n";
}

TEST_F(OutputSafety, SigintAndSigtermCancelTheCookWriteTheReportAndLeaveNoTemporary) {
  for (const int sig : {SIGINT, SIGTERM}) {
    const fs::path out = dir / ("out" + std::to_string(sig));
    BackgroundCook c({(test::presets() / "full_face.json").string(), "--proxy", "0.5", "--output-dir", out.string(), "--report",
                      (out / "report.json").string()},
                     dir / "log.txt");
    // Wait until the cook is busy (its first node done), then interrupt it.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (test::readText(dir / "log.txt").find(" computed ") == std::string::npos && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    kill(c.pid, sig);
    EXPECT_EQ(c.wait(), 128 + sig) << test::readText(dir / "log.txt");
    const json report = json::parse(test::readText(out / "report.json"));
    EXPECT_EQ(report["exit_code"], 128 + sig);
    int cancelled = 0;
    for (const auto& [id, n] : report["nodes"].items()) cancelled += n["status"] == "cancelled";
    EXPECT_GT(cancelled, 0) << report.dump(1);
    EXPECT_TRUE(temporariesUnder(out).empty());
    EXPECT_FALSE(fs::exists(out / "face_normals.exr")) << "the spline cannot have finished";
  }
}

TEST_F(OutputSafety, WritingThroughALinkKeepsTheLinkAndTheFileKeepsItsMode) {
  writeGraph("g.json", moldGraph(32, 1, "face.exr"));
  writeGraph("g2.json", moldGraph(32, 2, "face.exr"));
  ASSERT_EQ(cook(d("g.json") + " --quiet --output-dir " + d("library")).exitCode, 0);
  ASSERT_EQ(::chmod((dir / "library" / "face.exr").c_str(), 0600), 0);
  fs::create_directories(dir / "shot");
  fs::create_symlink(dir / "library" / "face.exr", dir / "shot" / "face.exr");
  ASSERT_EQ(cook(d("g2.json") + " --quiet --output-dir " + d("shot")).exitCode, 0);
  EXPECT_TRUE(fs::is_symlink(dir / "shot" / "face.exr"));
  struct stat st {};
  ASSERT_EQ(::stat((dir / "library" / "face.exr").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0600u);
  ASSERT_EQ(cook(d("g2.json") + " --quiet --output-dir " + d("ref")).exitCode, 0);
  EXPECT_EQ(test::readText(dir / "library" / "face.exr"), test::readText(dir / "ref" / "face.exr")) << "the link's target holds the new file";
}

TEST_F(OutputSafety, TwoCooksOfTheDefaultGraphGiveIdenticalBytes) {
  const std::string graph = (test::presets() / "full_face.json").string();
  ASSERT_EQ(cook(graph + " --proxy 0.125 --quiet --output-dir " + d("one")).exitCode, 0);
  ASSERT_EQ(cook(graph + " --proxy 0.125 --quiet --threads 1 --output-dir " + d("two")).exitCode, 0);
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir / "one")) {
    ++files;
    EXPECT_EQ(test::readText(e.path()), test::readText(dir / "two" / e.path().filename())) << e.path().filename() << " differs";
  }
  EXPECT_GE(files, 10);
  // --stamp is the opt-in for date and host.
  writeGraph("g.json", moldGraph(32, 1, "face.exr"));
  ASSERT_EQ(cook(d("g.json") + " --quiet --stamp --output-dir " + d("stamped")).exitCode, 0);
  const std::string stamped = test::readText(dir / "stamped" / "face.exr");
  ASSERT_EQ(cook(d("g.json") + " --quiet --output-dir " + d("plain")).exitCode, 0);
  const std::string plain = test::readText(dir / "plain" / "face.exr");
  // An EXR header attribute is name\0 type\0 int32 size, value; capDate is OpenEXR's date.
  auto capDateLength = [](const std::string& exr) {
    const std::string key("capDate\0string\0", 15);
    const auto at = exr.find(key);
    if (at == std::string::npos) return -1;
    std::int32_t size = 0;
    std::memcpy(&size, exr.data() + at + key.size(), 4);
    return static_cast<int>(size);
  };
  EXPECT_EQ(capDateLength(stamped), 19) << "YYYY:MM:DD hh:mm:ss";
  EXPECT_NE(stamped.find("HostComputer"), std::string::npos);
  EXPECT_LE(capDateLength(plain), 0) << "no date unless asked";
  EXPECT_EQ(plain.find("HostComputer"), std::string::npos);
}

namespace {
std::string cachedGraph() {
  return R"({"format":"skingraph","version":2,"nodes":[
    {"id":"mold","type":"VirtualMold","params":{"size":256,"seed":5}},
    {"id":"flat","type":"Flatten","params":{}},
    {"id":"grow","type":"Synthesize","params":{"width":128,"height":128}},
    {"id":"save_exr","type":"SaveImage","params":{"path":"flat.exr","bit_depth":"float"}},
    {"id":"save_png","type":"SaveImage","params":{"path":"grown.png"}}],
   "links":[{"from":"mold.normals","to":"flat.normals"},{"from":"flat.normals","to":"grow.exemplar"},
            {"from":"flat.normals","to":"save_exr.image"},{"from":"grow.normals","to":"save_png.image"}]})";
}

// Damages every entry of a cache folder a different way: flipped bytes,
// truncation, garbage.
// Damages every file of the cache folder, the sink ledger's records too
// (they must then count as absent); returns how many result entries it damaged.
int damageCacheEntries(const fs::path& cache) {
  int n = 0, entries = 0;
  for (const auto& e : fs::recursive_directory_iterator(cache)) {
    if (!e.is_regular_file()) continue;
    const fs::path p = e.path();
    std::string bytes = test::readText(p);
    if (n % 3 == 0) bytes[bytes.size() / 2] ^= 0x5a;
    if (n % 3 == 1) bytes.resize(bytes.size() / 3);
    if (n % 3 == 2) bytes.assign(bytes.size(), 'x');
    test::writeBytes(p, bytes);
    ++n;
    if (p.extension() == ".sgc") ++entries;
  }
  return entries;
}
}  // namespace

TEST_F(OutputSafety, FiveCooksSharingOneCacheFolderNeverCorruptAnEntryOrAnOutput) {
  writeGraph("g.json", cachedGraph());
  ASSERT_EQ(cook(d("g.json") + " --quiet --output-dir " + d("ref")).exitCode, 0);
  const std::string refExr = test::readText(dir / "ref" / "flat.exr"), refPng = test::readText(dir / "ref" / "grown.png");
  ASSERT_FALSE(refExr.empty());
  ASSERT_FALSE(refPng.empty());
  constexpr int kRounds = 10, kCooks = 5, kDamagedRound = 5;
  int recomputedAfterDamage = 0;
  for (int round = 0; round < kRounds; ++round) {
    if (round == kDamagedRound) {
      EXPECT_EQ(damageCacheEntries(dir / "cache"), 3) << "mold, flat and grow";
    }
    std::vector<std::unique_ptr<BackgroundCook>> cooks;
    for (int i = 0; i < kCooks; ++i) {
      const std::string tag = std::to_string(round) + "_" + std::to_string(i);
      cooks.push_back(std::make_unique<BackgroundCook>(
          std::vector<std::string>{(dir / "g.json").string(), "--quiet", "--threads", "1", "--cache-dir", (dir / "cache").string(),
                                   "--output-dir", (dir / ("out" + tag)).string(), "--report", (dir / ("r" + tag + ".json")).string()},
          dir / ("log" + tag + ".txt")));
    }
    for (int i = 0; i < kCooks; ++i) {
      const std::string tag = std::to_string(round) + "_" + std::to_string(i);
      ASSERT_EQ(cooks[i]->wait(), 0) << "round " << round << " cook " << i << ": " << test::readText(dir / ("log" + tag + ".txt"));
      EXPECT_EQ(test::readText(dir / ("out" + tag) / "flat.exr"), refExr) << "round " << round << " cook " << i;
      EXPECT_EQ(test::readText(dir / ("out" + tag) / "grown.png"), refPng) << "round " << round << " cook " << i;
      const json report = json::parse(test::readText(dir / ("r" + tag + ".json")));
      // Once a round has stored the entries, every cook after it takes flat and
      // grow from the cache (mold is then not needed); damaged ones are recomputed.
      if (round > 0 && round != kDamagedRound) {
        EXPECT_EQ(report["cached"], 2) << "round " << round << " cook " << i;
      }
      if (round == kDamagedRound) recomputedAfterDamage += report["computed"].get<int>() - 2;  // beyond the two sinks
    }
  }
  EXPECT_GE(recomputedAfterDamage, 2) << "the damaged entries were detected and recomputed, not trusted";
  EXPECT_TRUE(temporariesUnder(dir / "cache").empty());
}
