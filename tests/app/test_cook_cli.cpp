// skingraph-cook end to end: the real executable, real files, real exit codes.
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "CookCliFixture.h"
#include "io/ImageFile.h"
#include "support/TestPaths.h"

using namespace skg;
using nlohmann::json;

TEST_F(CookCli, CooksEverySinkAndReportsPerNode) {
  const auto r = cook(d("graph.json") + " --output-dir " + d("out") + " --report " + d("report.json"));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "albedo.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "albedo_copy.exr"));
  EXPECT_NE(r.output.find("load"), std::string::npos) << "a progress line per node";
  const json rep = report();
  EXPECT_EQ(rep["exit_code"], 0);
  EXPECT_EQ(rep["nodes"]["load"]["status"], "computed");
  EXPECT_EQ(rep["nodes"]["save"]["files"][0], (dir / "out" / "albedo.png").string());
  EXPECT_GE(rep["nodes"]["load"]["seconds"].get<double>(), 0.0);
  EXPECT_EQ(rep["files"].size(), 2u);
}

TEST_F(CookCli, SetOverridesAreParsedByTypeAndValidated) {
  auto r = cook(d("graph.json") + " --output-dir " + d("out") + " --set save.bit_depth=8 --set save.path=small.png");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  ImageReadInfo info;
  readImageFile(dir / "out" / "small.png", ColorSpace::Auto, &info);
  EXPECT_EQ(info.fileBits, 8);

  r = cook(d("graph.json") + " --set save.bit_depth=12");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("node 'save' parameter 'bit_depth'"), std::string::npos) << r.output;
  r = cook(d("graph.json") + " --set save.nope=1");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("no parameter 'nope'"), std::string::npos) << r.output;
  r = cook(d("graph.json") + " --set ghost.path=x");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("no node 'ghost'"), std::string::npos) << r.output;
}

TEST_F(CookCli, ExitCodeOneNamesTheFailedNodeInTheReport) {
  const auto r = cook(d("graph.json") + " --output-dir " + d("out") + " --report " + d("report.json") +
                      " --set load.path=missing.exr");
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_NE(r.output.find("missing.exr: no such file"), std::string::npos) << r.output;
  const json rep = report();
  EXPECT_EQ(rep["exit_code"], 1);
  EXPECT_EQ(rep["nodes"]["load"]["status"], "error");
  EXPECT_NE(rep["nodes"]["load"]["error"].get<std::string>().find("missing.exr"), std::string::npos);
  EXPECT_EQ(rep["nodes"]["save"]["status"], "error");
}

TEST_F(CookCli, ExitCodeTwoForInvalidGraphsAndCommandLines) {
  EXPECT_EQ(cook("").exitCode, 2);
  EXPECT_EQ(cook(d("graph.json") + " --frobnicate").exitCode, 2);
  EXPECT_EQ(cook(d("graph.json") + " --threads zero").exitCode, 2);
  EXPECT_EQ(cook(d("absent.json")).exitCode, 2);
  writeGraph("cycle.json", R"({"format":"skingraph","version":2,"nodes":[{"id":"a","type":"SaveImage"}],"links":[]})");
  const auto r = cook(d("cycle.json"));
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("required input 'image' is not connected"), std::string::npos) << r.output;
  writeGraph("nosink.json", R"({"format":"skingraph","version":2,"nodes":[{"id":"a","type":"LoadImage","params":{"path":"x.png"}}]})");
  EXPECT_NE(cook(d("nosink.json")).output.find("no sink"), std::string::npos);
}

TEST_F(CookCli, CacheDirReusesUpstreamResultsAcrossRuns) {
  const std::string common = d("graph.json") + " --output-dir " + d("out") + " --cache-dir " + d("cache");
  ASSERT_EQ(cook(common + " --report " + d("first.json")).exitCode, 0);
  EXPECT_EQ(report("first.json")["nodes"]["load"]["status"], "computed");
  const auto r = cook(common + " --set save.bit_depth=8 --report " + d("second.json"));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const json second = report("second.json");
  EXPECT_EQ(second["nodes"]["load"]["status"], "cached");
  EXPECT_EQ(second["nodes"]["load"]["cache"], "disk");
  EXPECT_EQ(second["nodes"]["save"]["status"], "computed");
}

TEST_F(CookCli, ListNodesDescribesEveryType) {
  const auto r = cook("--list-nodes");
  ASSERT_EQ(r.exitCode, 0);
  const json doc = json::parse(r.output);
  std::set<std::string> names;
  for (const auto& t : doc["types"]) names.insert(t["name"].get<std::string>());
  EXPECT_TRUE(names.count("LoadImage"));
  EXPECT_TRUE(names.count("SaveImage"));
}

TEST_F(CookCli, TextureStatsFiguresGoIntoTheReport) {
  writeGraph("grow.json", R"({"format":"skingraph","version":2,"nodes":[
    {"id":"mold","type":"VirtualMold","params":{"region":"nose","size":96}},
    {"id":"ps","type":"PhotometricStereo"},
    {"id":"grow","type":"Synthesize","params":{"width":256,"height":256,"patch":24}},
    {"id":"stats","type":"TextureStats","params":{"path":"stats.json"}}],
   "links":[{"from":"mold.photos","to":"ps.photos"},{"from":"ps.normals","to":"grow.exemplar"},
            {"from":"ps.normals","to":"stats.exemplar"},{"from":"grow.normals","to":"stats.texture"}]})");
  const auto r = cook(d("grow.json") + " --output-dir " + d("out") + " --report " + d("report.json"));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const json stats = report()["nodes"]["stats"]["report"];
  ASSERT_TRUE(stats.is_object()) << report().dump(2);
  for (const char* key : {"hist_l1", "psd", "pore_density_ratio", "coverage", "repetition"}) EXPECT_TRUE(stats.contains(key)) << key;
  EXPECT_LT(stats["hist_l1"].get<double>(), 0.1);
  EXPECT_EQ(json::parse(test::readText(dir / "out" / "stats.json")), stats);
}

TEST_F(CookCli, ComputationsOverTheTimeOrMemoryLimitAreRefusedWithTheEstimateBeforeTheyStart) {
  // Wei-Levoy's exhaustive search at 512 x 512 from a 128 x 128 exemplar:
  // about 3 minutes on the benchmark machine, so over a 30 s limit.
  writeGraph("exhaustive.json", R"({"format":"skingraph","version":2,"nodes":[
    {"id":"mold","type":"VirtualMold","params":{"size":128}},
    {"id":"grow","type":"Synthesize","params":{"method":"wei_levoy","search":"exhaustive","width":512,"height":512}},
    {"id":"save","type":"SaveImage","params":{"path":"grown.exr"}}],
   "links":[{"from":"mold.normals","to":"grow.exemplar"},{"from":"grow.normals","to":"save.image"}]})");
  auto r = cook(d("exhaustive.json") + " --max-seconds 30 --output-dir " + d("out") + " --report " + d("report.json"));
  EXPECT_EQ(r.exitCode, 1) << r.output;
  const std::string message = report()["nodes"]["grow"]["error"];
  for (const char* part : {"Wei-Levoy", "512 x 512", "128 x 128", "would take about", "--max-seconds", "search=tsvq"})
    EXPECT_NE(message.find(part), std::string::npos) << part << " in: " << message;
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "grown.exr"));

  // A 16384-wide albedo (16384 x 8192 RGBA float, twice over) is 4 GiB: over 1 GiB.
  writeGraph("albedo.json", R"({"format":"skingraph","version":2,"nodes":[
    {"id":"head","type":"DefaultHead","params":{"albedo_width":16384}},
    {"id":"save","type":"SaveImage","params":{"path":"albedo.exr"}}],
   "links":[{"from":"head.albedo","to":"save.image"}]})");
  r = cook(d("albedo.json") + " --max-memory-gb 1 --output-dir " + d("out") + " --report " + d("report.json"));
  EXPECT_EQ(r.exitCode, 1) << r.output;
  const std::string memory = report()["nodes"]["head"]["error"];
  for (const char* part : {"16384 x 8192", "4.0 GiB", "1.0 GiB", "--max-memory-gb", "albedo_width"})
    EXPECT_NE(memory.find(part), std::string::npos) << part << " in: " << memory;

  for (const char* bad : {"--max-seconds 0", "--max-seconds -5", "--max-seconds soon", "--max-memory-gb 0", "--max-memory-gb=lots"}) {
    r = cook(d("albedo.json") + " " + bad);
    EXPECT_EQ(r.exitCode, 2) << bad;
    EXPECT_NE(r.output.find(std::string(bad).substr(0, std::string(bad).find_first_of(" ="))), std::string::npos) << r.output;
  }
}
