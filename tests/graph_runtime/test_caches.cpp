#include <fstream>

#include <gtest/gtest.h>

#include "graph_runtime/Runtime.h"
#include "support/TestNodes.h"
#include "support/TestPaths.h"

using namespace skg;

namespace {

CachedResult sampleResult() {
  CachedResult r;
  cv::Mat img(3, 5, CV_32FC3);
  cv::randu(img, -1.0f, 1.0f);
  r.outputs.push_back(std::make_shared<ImageValue>(img));
  cv::Mat n(2, 2, CV_32FC3, cv::Scalar(0, 0, 1));
  cv::Mat mask(2, 2, CV_8UC1, cv::Scalar(255));
  mask.at<unsigned char>(1, 1) = 0;
  r.outputs.push_back(std::make_shared<NormalMapValue>(n, mask));
  MeshData m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  m.uvs = {{0, 0}, {1, 0}, {0, 1}};
  m.triangles = {{0, 1, 2}};
  r.outputs.push_back(std::make_shared<MeshValue>(m));
  r.outputs.push_back(std::make_shared<LabelMapValue>(cv::Mat(2, 3, CV_32SC1, cv::Scalar(1)), std::vector<std::string>{"a", "b"}));
  r.outputs.push_back(std::make_shared<ReportValue>(nlohmann::json{{"hist_l1", 0.05}}));
  return r;
}

Hash128 key(const char* s) {
  Hasher h;
  h.append(std::string_view(s));
  return h.finish();
}

}  // namespace

TEST(DiskCache, RoundTripsEveryValueType) {
  test::TempDir dir;
  DiskCache disk(dir.path());
  const CachedResult r = sampleResult();
  disk.store(key("k"), r);
  const CachedResultPtr back = disk.load(key("k"));
  ASSERT_TRUE(back);
  ASSERT_EQ(back->outputs.size(), r.outputs.size());
  const auto& a = std::static_pointer_cast<const ImageValue>(r.outputs[0])->image();
  const auto& b = std::static_pointer_cast<const ImageValue>(back->outputs[0])->image();
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_EQ(std::static_pointer_cast<const NormalMapValue>(back->outputs[1])->mask().at<unsigned char>(1, 1), 0);
  EXPECT_EQ(std::static_pointer_cast<const MeshValue>(back->outputs[2])->mesh().uvs[2], glm::vec2(0, 1));
  EXPECT_EQ(std::static_pointer_cast<const LabelMapValue>(back->outputs[3])->names()[1], "b");
  EXPECT_EQ(std::static_pointer_cast<const ReportValue>(back->outputs[4])->doc()["hist_l1"], 0.05);
  EXPECT_FALSE(disk.load(key("absent")));
}

TEST(DiskCache, CorruptTruncatedAndMisplacedEntriesAreRejected) {
  test::TempDir dir;
  DiskCache disk(dir.path());
  disk.store(key("flip"), sampleResult());
  disk.store(key("cut"), sampleResult());
  disk.store(key("moved"), sampleResult());
  {
    std::fstream f(disk.entryPath(key("flip")), std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(200);
    f.put('\x5a');
  }
  std::filesystem::resize_file(disk.entryPath(key("cut")), std::filesystem::file_size(disk.entryPath(key("cut"))) - 9);
  std::filesystem::create_directories(disk.entryPath(key("other")).parent_path());
  std::filesystem::rename(disk.entryPath(key("moved")), disk.entryPath(key("other")));

  EXPECT_FALSE(disk.load(key("flip")));
  EXPECT_NE(disk.lastRejection().find("checksum"), std::string::npos) << disk.lastRejection();
  EXPECT_FALSE(std::filesystem::exists(disk.entryPath(key("flip")))) << "a corrupt entry is removed";
  EXPECT_FALSE(disk.load(key("cut")));
  EXPECT_NE(disk.lastRejection().find("truncated"), std::string::npos) << disk.lastRejection();
  EXPECT_FALSE(disk.load(key("other")));
  EXPECT_NE(disk.lastRejection().find("wrong key"), std::string::npos) << disk.lastRejection();
}

TEST(DiskCache, EvaluatorReusesEntriesAcrossProcessesAndRecomputesCorruptOnes) {
  NodeRegistry registry;
  test::registerTestNodes(registry);
  test::TempDir dir;
  Graph g(registry);
  g.addNode("Constant", "c");
  g.addNode("Scale", "s");
  g.setParamJson("s", "gain", 3.0);
  g.connect("c.out", "s.in");
  {
    MemoryCache mem(1 << 20);
    DiskCache disk(dir.path());
    Evaluator(mem, &disk).cook(g, {"s"});
  }
  test::computeLog().clear();
  MemoryCache fresh(1 << 20);  // a new process: empty memory cache
  DiskCache disk(dir.path());
  Evaluator ev(fresh, &disk);
  const CookResult r = ev.cook(g, {"s"});
  EXPECT_EQ(test::computeLog().total(), 0);
  EXPECT_EQ(r.nodes.at("s").source, ResultSource::DiskCache);

  // Corrupt the entry of "s": it must be recomputed from "c", which is still good.
  const auto path = disk.entryPath(ev.hashOf(g, "s"));
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(-20, std::ios::end);
    f.put('\x01');
  }
  MemoryCache fresh2(1 << 20);
  Evaluator ev2(fresh2, &disk);
  const CookResult r2 = ev2.cook(g, {"s"});
  EXPECT_TRUE(r2.ok);
  EXPECT_EQ(r2.nodes.at("s").source, ResultSource::Computed);
  EXPECT_EQ(r2.nodes.at("c").source, ResultSource::DiskCache);
  EXPECT_FLOAT_EQ(std::static_pointer_cast<const ImageValue>(r2.results.at("s")->outputs[0])->image().at<float>(0, 0), 3.0f);
}

TEST(MemoryCache, OversizedResultsAreNotKept) {
  MemoryCache cache(100);
  auto r = std::make_shared<CachedResult>(sampleResult());
  cache.insert(key("big"), r);
  EXPECT_FALSE(cache.contains(key("big")));
  EXPECT_EQ(cache.stats().bytes, 0u);
}

TEST(FileFingerprint, EditingAReadFileChangesTheHash) {
  NodeRegistry registry;
  NodeTypeInfo t;
  t.name = "ReadsFile";
  t.kernel = std::make_shared<FunctionKernel>([](ComputeContext&) {});
  t.params = {ParamSpec::file("path", "data.txt", FileRole::Read, "")};
  registry.add(t);
  test::TempDir dir;
  Graph g(registry);
  g.baseDir = dir.path();
  g.addNode("ReadsFile", "r");
  MemoryCache mem(1 << 20);
  Evaluator ev(mem);
  const Hash128 missing = ev.hashOf(g, "r");
  std::ofstream(dir / "data.txt") << "one";
  const Hash128 first = ev.hashOf(g, "r");
  EXPECT_NE(first, missing);
  std::ofstream(dir / "data.txt") << "three";  // size changes
  EXPECT_NE(ev.hashOf(g, "r"), first);
}
