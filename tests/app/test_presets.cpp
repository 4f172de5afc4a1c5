// Every shipped preset cooks headless, through the real skingraph-cook.
#include <set>

#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "BuiltinNodes.h"
#include "capture/PhotometricStereo.h"
#include "graph_runtime/GraphFile.h"
#include "graph_runtime/GraphInstance.h"
#include "io/ImageFile.h"
#include "mesh/DefaultHead.h"
#include "mesh/UvDistortion.h"
#include "support/GltfValidator.h"
#include "support/TestPaths.h"

using namespace skg;

namespace {

test::CommandResult cook(const std::string& args) { return test::runCommand(test::cookExecutable().string() + " " + args); }

// --set arguments that cook full_face.json with a w x h face map and 128^2 molds.
std::string reducedFaceMap(int w, int h) {
  std::string sets;
  auto wh = [&](const std::string& node) {
    return " --set " + node + ".width=" + std::to_string(w) + " --set " + node + ".height=" + std::to_string(h);
  };
  for (const std::string r : {"forehead", "nose", "cheek", "chin"})
    sets += " --set mold_" + r + ".size=128" + wh("grow_" + r) + wh("select_" + r) + " --set select_" + r + ".margin=" + std::to_string(w / 25);
  return sets + wh("spline") + " --set spline.amplitude=" + std::to_string(w / 85) + " --set regions.id_width=" + std::to_string(w) +
         " --set regions.id_height=" + std::to_string(h);
}

}  // namespace

TEST(Presets, CaptureCooksItsBundledExample) {
  test::TempDir out;
  const auto r = cook((test::presets() / "capture.json").string() + " --output-dir " + out.path().string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  for (const char* f : {"normals.exr", "normals_raw.exr", "albedo.exr"}) EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
  const cv::Mat flat = readImageFile(out / "normals.exr", ColorSpace::Auto);
  const cv::Mat raw = readImageFile(out / "normals_raw.exr", ColorSpace::Auto);
  // The example mold is curved: flattening brings the mean normal to +Z.
  EXPECT_GT(cv::mean(flat)[2], cv::mean(raw)[2]);
  EXPECT_NEAR(cv::mean(flat)[0], 0.0, 0.02);
}

TEST(Presets, CaptureProcessesADiligentFolderWithTheRobustSolver) {
  SKG_REQUIRE_SHARED_DATA("diligent/catPNG");
  const auto dir = test::sharedData() / "diligent" / "catPNG";
  test::TempDir out;
  const auto r = cook((test::presets() / "capture.json").string() + " --set photos.path=" + dir.string() +
                      " --set ps.method=robust --output-dir " + out.path().string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const cv::Mat normals = readImageFile(out / "normals_raw.exr", ColorSpace::Auto);
  const cv::Mat gt = readImageFile(dir / "normal_gt.exr", ColorSpace::Auto);
  cv::Mat mask = readImageFile(dir / "mask.png", ColorSpace::Linear), m8;
  cv::extractChannel(mask, mask, 0);
  cv::compare(mask, 0.5, m8, cv::CMP_GT);
  EXPECT_LT(meanAngularErrorDeg(normals, gt, m8), 8.0) << "least squares gives 8.76 on cat";
}

TEST(Presets, FullFaceCooksAtReducedSize) {
  test::TempDir out;
  std::string sets;
  sets += reducedFaceMap(512, 256) + " --set head.albedo_width=256";
  for (const char* v : {"render", "render_flat"}) sets += std::string(" --set ") + v + ".width=160 --set " + v + ".height=120";
  const auto res = cook((test::presets() / "full_face.json").string() + sets + " --output-dir " + out.path().string() +
                        " --report " + (out / "report.json").string());
  ASSERT_EQ(res.exitCode, 0) << res.output;
  const auto report = nlohmann::json::parse(test::readText(out / "report.json"));
  EXPECT_EQ(report["files"].size(), 20u) << "4 regions x 2 maps, the face map x 2, the albedo, the regions, 2 renders, and the "
                                           "deliverables: MikkTSpace map, height, displacement, cavity, ID map, head.glb";
  ImageReadInfo info;
  const cv::Mat n = readImageFile(out / "nose_normals.png", ColorSpace::Linear, &info);
  EXPECT_EQ(info.fileBits, 16) << "normal maps are 16-bit PNG by default";
  EXPECT_EQ(n.cols, 128);
  readImageFile(out / "face_normals_mikktspace.png", ColorSpace::Linear, &info);
  EXPECT_EQ(info.fileBits, 16);
  readImageFile(out / "displacement.exr", ColorSpace::Linear, &info);
  EXPECT_TRUE(info.fileIsFloat);
  EXPECT_EQ(info.fileBits, 32) << "displacement is float EXR";
  const cv::Mat id = readImageFile(out / "regions_id.png", ColorSpace::Linear, &info);
  EXPECT_EQ(info.fileBits, 8);
  EXPECT_EQ(id.size(), cv::Size(512, 256)) << "the ID map is at the face map's size";
  SKG_EXPECT_VALID_GLTF(out / "head.glb");
}

TEST(Presets, FullFaceRendersTheHeadWithVisibleFineStructure) {
  test::TempDir out;
  const std::string sets = reducedFaceMap(1024, 512) + " --set head.albedo_width=512"
      " --set render.width=200 --set render.height=150 --set render_flat.width=200 --set render_flat.height=150";
  const auto res = cook((test::presets() / "full_face.json").string() + sets + " --output-dir " + out.path().string());
  ASSERT_EQ(res.exitCode, 0) << res.output;
  const cv::Mat with = readImageFile(out / "head.png", ColorSpace::Auto), without = readImageFile(out / "head_no_fine_structure.png", ColorSpace::Auto);
  ASSERT_EQ(with.size(), cv::Size(200, 150));
  EXPECT_GT(cv::mean(with)[0], 0.02) << "the head is lit, not black";
  EXPECT_GT(cv::norm(with, without, cv::NORM_L1) / cv::norm(without, cv::NORM_L1), 0.002) << "fine structure changes the render";
}

// The displacement a renderer reads is slope x texel size: the preset's
// texel_mm must be the default head's, or every height lands scaled (a face
// map laid out anew would otherwise leave a stale constant behind).
TEST(Presets, FullFaceIntegratesHeightAtTheDefaultHeadsFaceTexelSize) {
  std::ifstream in(test::presets() / "full_face.json");
  const nlohmann::json graph = nlohmann::json::parse(in);
  double texelMm = 0.0;
  int faceWidth = 0, faceHeight = 0;
  for (const nlohmann::json& n : graph.at("nodes")) {
    if (n.at("type") == "HeightFromNormals") texelMm = n.at("params").at("texel_mm").get<double>();
    if (n.at("id") == "spline") faceWidth = n.at("params").value("width", 4096), faceHeight = n.at("params").value("height", 2048);
  }
  ASSERT_GT(texelMm, 0.0) << "full_face.json has a HeightFromNormals with texel_mm";
  ASSERT_GT(faceWidth, 0) << "full_face.json's face map (spline)";
  const DefaultHead head = makeDefaultHeadWithCharts();
  const DistortionSummary face = summarizeDistortion(uvDistortion(head.mesh, cv::Size(faceWidth, faceHeight)),
                                                     [&](std::size_t t) { return head.triangleChart[t] == HeadChart::Face; });
  const double faceTexelMm = 10.0 / std::sqrt(face.densityP50);  // texels per cm^2 to mm per texel
  EXPECT_NEAR(texelMm, faceTexelMm, 0.05 * faceTexelMm) << "the face island's median texel is " << faceTexelMm << " mm";
}

TEST(Presets, EveryRegionPresetCooksAndItsExposedParametersWork) {
  for (const char* region : {"forehead", "nose", "cheek", "chin"}) {
    test::TempDir out;
    const std::string preset = (test::presets() / "regions" / (std::string(region) + ".json")).string();
    const std::string small = " --set width=192 --set height=192 --output-dir " + out.path().string();
    const auto a = cook(preset + small + " --report " + (out / "a.json").string());
    ASSERT_EQ(a.exitCode, 0) << region << ": " << a.output;
    const cv::Mat base = readImageFile(out / (std::string(region) + "_grown.png"), ColorSpace::Linear);
    EXPECT_EQ(base.cols, 192);
    EXPECT_TRUE(nlohmann::json::parse(test::readText(out / "a.json"))["nodes"]["stats"]["report"].contains("hist_l1"));
    ASSERT_EQ(cook(preset + small + " --set pore_scale=1.5").exitCode, 0);
    const cv::Mat bigger = readImageFile(out / (std::string(region) + "_grown.png"), ColorSpace::Linear);
    EXPECT_GT(cv::norm(base, bigger, cv::NORM_L1) / base.total(), 0.01) << region << ": pore_scale changed nothing";
  }
  const std::string nose = (test::presets() / "regions" / "nose.json").string();
  auto r = cook(nose + " --set pore_size=2");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("no exposed parameter 'pore_size' (it exposes: pore_scale"), std::string::npos) << r.output;
  r = cook(nose + " --set pore_scale=3");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("above the maximum 2"), std::string::npos) << "the preset's own range is narrower: " << r.output;
}

TEST(Presets, SameNamedPresetsOnTheSearchPathAreReportedNotShadowedSilently) {
  test::TempDir studio;
  std::filesystem::copy_file(test::presets() / "regions" / "nose.json", studio / "nose.json");
  std::filesystem::copy_file(test::presets() / "regions" / "cheek.json", studio / "studio_cheek.json");
  const auto r = test::runCommand("SKINGRAPH_PRESET_PATH=" + studio.path().string() + " " + test::cookExecutable().string() + " --list-presets");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("studio_cheek"), std::string::npos) << "presets from SKINGRAPH_PRESET_PATH are found";
  // The studio's folder comes first: its nose overrides the shipped one, which is listed as unused.
  EXPECT_NE(r.output.find("nose  " + (studio / "nose.json").string()), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("also named 'nose': " + (test::presets() / "regions" / "nose.json").string()), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("warning: two presets named 'nose'"), std::string::npos) << r.output;
}

TEST(Presets, ABadPresetOnTheSearchPathIsReportedAndTheRestAreListed) {
  test::TempDir studio;
  std::filesystem::copy_file(test::presets() / "regions" / "cheek.json", studio / "studio_cheek.json");
  // Each of these once aborted the whole listing.
  std::ofstream(studio / "bad_target.json") << R"({"format":"skingraph","version":2,"metadata":{"exposed":[{"name":"a","targets":[5]}]},"nodes":[]})";
  std::ofstream(studio / "bad_version.json") << R"({"format":"skingraph","version":1e400,"nodes":[]})";
  std::ofstream(studio / "bad_deep.json") << R"({"format":"skingraph","version":2,"metadata":)" << std::string(10000, '[')
                                          << std::string(10000, ']') << R"(,"nodes":[]})";
  const auto r = test::runCommand("SKINGRAPH_PRESET_PATH=" + studio.path().string() + " " + test::cookExecutable().string() + " --list-presets");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("studio_cheek"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("nose"), std::string::npos) << "the shipped presets are still listed";
  for (const char* bad : {"bad_target.json", "bad_version.json", "bad_deep.json"})
    EXPECT_NE(r.output.find(std::string("preset ") + (studio / bad).string() + " cannot be read"), std::string::npos) << bad << "\n" << r.output;
}

TEST(Presets, FullFaceCooksAsAProxyWithEveryResolutionScaled) {
  test::TempDir out;
  const auto res = cook((test::presets() / "full_face.json").string() + " --proxy 0.125 --quiet --output-dir " + out.path().string());
  ASSERT_EQ(res.exitCode, 0) << res.output;
  const cv::Mat face = readImageFile(out / "face_normals.exr", ColorSpace::Linear);
  EXPECT_EQ(face.cols, 512);
  EXPECT_EQ(face.rows, 256);
  EXPECT_EQ(readImageFile(out / "albedo.png", ColorSpace::Auto).cols, 256);
  // Still textured: the pores and furrows survive the coarser texels.
  cv::Mat z;
  cv::extractChannel(face, z, 2);
  double minZ = 0, maxZ = 0;
  cv::minMaxLoc(z, &minZ, &maxZ);
  EXPECT_LT(minZ, 0.98) << "pores and furrows survive the proxy";
  const auto bad = cook((test::presets() / "full_face.json").string() + " --proxy 2 --output-dir " + out.path().string());
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_NE(bad.output.find("--proxy"), std::string::npos) << bad.output;
}

TEST(Presets, LeePerrySmithRendersWithItsColourMapAndAFaceMapGrownInItsUvLayout) {
  SKG_REQUIRE_SHARED_DATA("heads/LeePerrySmith/LeePerrySmith.glb");
  test::TempDir out;
  const auto graph = test::presets().parent_path() / "docs" / "graphs" / "leeperrysmith_face.json";
  const auto res = cook(graph.string() + " --proxy 0.5 --quiet --output-dir " + out.path().string() +
                        " --set render.width=400 --set render.height=400 --set render_flat.width=400 --set render_flat.height=400");
  ASSERT_EQ(res.exitCode, 0) << res.output;
  EXPECT_EQ(readImageFile(out / "lee_face_normals.exr", ColorSpace::Linear).cols, 1024);
  // Five points on the colour map make four regions, each present in the labels.
  const cv::Mat labels = readImageFile(out / "lee_regions.png", ColorSpace::Linear);
  std::set<int> seen;
  for (int y = 0; y < labels.rows; y += 8)
    for (int x = 0; x < labels.cols; x += 8) seen.insert(int(std::lround(labels.at<float>(y, x) * 255)));
  EXPECT_EQ(seen.size(), 4u);
  const cv::Mat with = readImageFile(out / "lee_head.png", ColorSpace::Auto);
  const cv::Mat without = readImageFile(out / "lee_head_no_fine_structure.png", ColorSpace::Auto);
  ASSERT_EQ(with.size(), cv::Size(400, 400));
  EXPECT_GT(cv::mean(with)[0], 0.05) << "the head is lit and textured";
  // The centre of the frame is the face: there the grown map changes the shading measurably.
  const cv::Rect face(100, 60, 200, 200);
  EXPECT_GT(cv::norm(with(face), without(face), cv::NORM_L1) / cv::norm(without(face), cv::NORM_L1), 0.01);
}

TEST(Presets, ARegionPlacedAsAGraphInstanceCooksAsThePresetDoesWithItsParametersSetOnTheInstance) {
  test::TempDir dir;
  const std::string nose = (test::presets() / "regions" / "nose.json").string();
  const nlohmann::json preset = nlohmann::json::parse(test::readText(nose));
  const nlohmann::json host = {
      {"format", "skingraph"},
      {"version", 3},
      {"nodes",
       {{{"id", "nose1"}, {"instance", {{"preset", "nose"}, {"revision", 1}, {"graph", preset}}}, {"params", {{"width", 96}, {"height", 96}}}},
        {{"id", "save"}, {"type", "SaveImage"}, {"params", {{"path", "host_nose.png"}}}}}},
      {"links", {{{"from", "nose1.normals"}, {"to", "save.image"}}}}};
  std::ofstream(dir / "host.json") << host.dump(2);
  const auto viaInstance = cook((dir / "host.json").string() + " --set nose1.pore_scale=1.5 --output-dir " + (dir / "a").string() +
                                " --report " + (dir / "report.json").string());
  ASSERT_EQ(viaInstance.exitCode, 0) << viaInstance.output;
  const nlohmann::json report = nlohmann::json::parse(test::readText(dir / "report.json"));
  EXPECT_EQ(report["nodes"]["nose1"]["type"], "nose");
  EXPECT_EQ(report["nodes"]["nose1/grow"]["type"], "Synthesize") << "the report lists the inner nodes with their own figures";
  EXPECT_EQ(report["nodes"]["nose1/grow"]["status"], "computed");
  EXPECT_NE(viaInstance.output.find("nose1/grow"), std::string::npos) << "progress names the inner nodes: " << viaInstance.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "a" / "nose_grown.png")) << "the contents' own sink is not cooked";
  const auto direct = cook(nose + " --set width=96 --set height=96 --set pore_scale=1.5 --output-dir " + (dir / "b").string());
  ASSERT_EQ(direct.exitCode, 0) << direct.output;
  const cv::Mat a = readImageFile(dir / "a" / "host_nose.png", ColorSpace::Linear);
  const cv::Mat b = readImageFile(dir / "b" / "nose_grown.png", ColorSpace::Linear);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0) << "the same contents and settings: the same pixels";
  const auto outOfRange = cook((dir / "host.json").string() + " --set nose1.pore_scale=3");
  EXPECT_EQ(outOfRange.exitCode, 2);
  EXPECT_NE(outOfRange.output.find("above the maximum 2"), std::string::npos) << "the preset's range holds on the instance: " << outOfRange.output;
}

TEST(Presets, TheRegionInstancesExampleHoldsTheShippedPresetsAndCooks) {
  NodeRegistry registry;
  registerBuiltinNodes(registry);
  const std::filesystem::path example = test::presets().parent_path() / "docs" / "graphs" / "region_instances.json";
  const Graph host = loadGraph(example, registry);
  int instances = 0;
  for (const auto& [id, n] : host.nodes()) {
    if (!n.instance) continue;
    ++instances;
    const Graph preset = loadGraph(test::presets() / "regions" / (n.instance->preset + ".json"), registry);
    EXPECT_EQ(contentHashOf(n.instance->contents), contentHashOf(preset))
        << id << " holds an older " << n.instance->preset << ".json: open the example in the editor, Update from Preset, save";
  }
  EXPECT_EQ(instances, 3);
  test::TempDir out;
  std::string small;
  for (const char* r : {"forehead1", "nose1", "cheek1"}) small += std::string(" --set ") + r + ".width=96 --set " + r + ".height=96";
  const auto r = cook(example.string() + small + " --output-dir " + out.path().string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(readImageFile(out / "nose_instance.png", ColorSpace::Linear).cols, 96);
}
