// Corpus cases made of broken input files: images, photo sets (lights.json
// and DiLiGenT folders) and meshes (BadInputCorpus.h).
#include <sys/stat.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "BadInputCorpus.h"
#include "io/ImageFile.h"
#include "support/TestPaths.h"

namespace skg::test {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Noise, so that every format's pixel data fills most of its file (a smooth
// gradient compresses to a few bytes, and a cut at 99% would only drop the end marker).
cv::Mat testImage(int size) {
  cv::Mat m(size, size, CV_32FC3);
  std::uint32_t state = 12345;
  for (int r = 0; r < size; ++r)
    for (int c = 0; c < size; ++c)
      for (int k = 0; k < 3; ++k) {
        state = state * 1664525u + 1013904223u;
        m.at<cv::Vec3f>(r, c)[k] = float(state >> 8) / float(1u << 24);
      }
  return m;
}

// Broken variants of a valid file: cut at fractions of its length, one byte
// flipped in its header and in its body, emptied, and text in its place.
std::vector<std::pair<std::string, std::string>> brokenVariants(const std::string& whole) {
  std::vector<std::pair<std::string, std::string>> v;
  for (double f : {0.05, 0.3, 0.6, 0.9, 0.99}) v.emplace_back("cut at " + std::to_string(int(f * 100)) + "%", whole.substr(0, std::size_t(f * whole.size())));
  std::string flipped = whole;
  flipped[1] ^= 0x5a;  // inside every format's magic number
  v.emplace_back("magic byte flipped", flipped);
  v.emplace_back("empty", "");
  v.emplace_back("text", "this is not an image\n");
  return v;
}

}  // namespace

std::vector<BadInputCase> imageCases(const fs::path& dir) {
  fs::create_directories(dir);
  const std::string graph = (dir / "load.json").string();
  std::ofstream(graph) << R"({"format":"skingraph","version":2,"nodes":[
    {"id":"load","type":"LoadImage","params":{"path":"input.png"}},
    {"id":"save","type":"SaveImage","params":{"path":"out.exr"}}],
   "links":[{"from":"load.image","to":"save.image"}]})";
  std::vector<BadInputCase> cases;
  auto add = [&](const std::string& what, const fs::path& file, std::vector<std::string> culprit) {
    culprit.insert(culprit.begin(), file.filename().string());
    cases.push_back({"image: " + what, {graph, "--set", "load.path=" + file.string()}, std::move(culprit), 1});
  };
  int n = 0;
  for (const char* ext : {".png", ".exr", ".tif", ".jpg"}) {
    const fs::path whole = dir / (std::string("whole") + ext);
    ImageWriteOptions o;
    if (std::string(ext) == ".jpg") o.bitDepth = BitDepth::U8;
    writeImageFile(whole, testImage(96), o);
    for (const auto& [what, bytes] : brokenVariants(readText(whole))) {
      const fs::path f = dir / ("bad" + std::to_string(n++) + ext);
      writeBytes(f, bytes);
      add(std::string(ext + 1) + " " + what, f, {});
    }
  }
  {
    // A PNG whose header declares 200000 x 150000 pixels: refused before allocating.
    std::string png = readText(dir / "whole.png");
    auto be = [&](std::size_t at, std::uint32_t v) {
      for (int i = 0; i < 4; ++i) png[at + i] = char((v >> (24 - 8 * i)) & 0xff);
    };
    be(16, 200000);
    be(20, 150000);
    std::uint32_t c = 0xffffffffu;
    for (std::size_t i = 12; i < 29; ++i) {
      c ^= static_cast<unsigned char>(png[i]);
      for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
    }
    be(29, ~c);
    writeBytes(dir / "huge.png", png);
    add("a header declaring 30 gigapixels", dir / "huge.png", {"--max-memory-gb"});
  }
  {
    cv::Mat nan = testImage(8);
    nan.at<cv::Vec3f>(3, 3)[1] = std::numeric_limits<float>::quiet_NaN();
    writeImageFile(dir / "nan.exr", nan, ImageWriteOptions{BitDepth::Float, ColorSpace::Linear, false});
    add("NaN pixels", dir / "nan.exr", {"NaN"});
  }
  add("missing", dir / "absent.png", {"no such file"});
  fs::create_directories(dir / "folder.png");
  add("a folder", dir / "folder.png", {"folder"});
  ::mkfifo((dir / "fifo.png").c_str(), 0644);
  add("a FIFO", dir / "fifo.png", {"not a regular file"});
  fs::create_symlink("/dev/zero", dir / "zero.png");
  add("a link to /dev/zero", dir / "zero.png", {"not a regular file"});
  fs::create_symlink("/dev/urandom", dir / "random.exr");
  add("a link to /dev/urandom", dir / "random.exr", {"not a regular file"});
  fs::create_symlink(dir / "nowhere.png", dir / "dangling.png");
  add("a dangling link", dir / "dangling.png", {});
  // The same inputs through LoadNormalMap.
  const std::string nmGraph = (dir / "normals.json").string();
  std::ofstream(nmGraph) << R"({"format":"skingraph","version":2,"nodes":[
    {"id":"load","type":"LoadNormalMap","params":{"path":"input.png"}},
    {"id":"save","type":"SaveImage","params":{"path":"out.exr"}}],
   "links":[{"from":"load.normals","to":"save.image"}]})";
  for (const char* f : {"bad1.png", "bad9.exr", "huge.png", "fifo.png"})
    cases.push_back({std::string("normal map: ") + f, {nmGraph, "--set", "load.path=" + (dir / f).string()}, {f}, 1});
  return cases;
}

std::vector<BadInputCase> photoSetCases(const fs::path& dir) {
  fs::create_directories(dir);
  const fs::path example = presets() / "examples" / "capture_nose";
  const json lights = json::parse(readText(example / "lights.json"));
  std::vector<BadInputCase> cases;
  int n = 0;
  // A copy of the bundled capture with lights.json replaced (and files changed).
  auto capture = [&](const std::string& what, const json* replaced, const std::string& rawLights,
                     const std::function<void(const fs::path&)>& change, std::vector<std::string> culprit) {
    const fs::path folder = dir / ("set" + std::to_string(n++));
    fs::create_directories(folder);
    for (const auto& e : fs::directory_iterator(example))
      if (e.path().extension() == ".png") fs::copy_file(e.path(), folder / e.path().filename());
    writeBytes(folder / "lights.json", replaced ? replaced->dump(1) : rawLights);
    if (change) change(folder);
    cases.push_back({"photo set: " + what, {(presets() / "capture.json").string(), "--set", "photos.path=" + folder.string()},
                     std::move(culprit), 1});
  };
  auto edited = [&](const std::string& what, const std::string& pointer, const json& value, std::vector<std::string> culprit) {
    json l = lights;
    l[json::json_pointer(pointer)] = value;
    capture(what, &l, "", nullptr, std::move(culprit));
  };
  for (const json& v : {json("x"), json(5), json(nullptr), json::object()}) edited("lights not an array", "/lights", v, {"lights.json", "lights"});
  for (const json& v : {json("x"), json::array({1, 2}), json::array({0, 0, 0}), json::array({"a", 0, 1}), json(nullptr)})
    edited("a bad direction", "/lights/1/direction", v, {"lights.json", "direction"});
  for (const json& v : {json(0), json(-1), json(1e9), json("bright")})
    edited("a bad intensity", "/lights/2/intensity", v, {"lights.json", "intensity"});
  edited("an image name that is a number", "/lights/0/image", 5, {"lights.json", "light 0", "image"});
  edited("an empty image name", "/lights/0/image", "", {"lights.json", "light 0", "\"image\" is empty"});
  edited("a missing image", "/lights/0/image", "absent.png", {"absent.png", "no such file"});
  edited("an image outside the folder", "/lights/0/image", "../../../no/such/photo.png", {"photo.png", "no such file"});
  edited("a bad colour space", "/color_space", "cmyk", {"lights.json", "color_space"});
  edited("a light that is not an object", "/lights/3", 7, {"lights.json"});
  {
    json two = lights;
    two["lights"] = json::array({lights["lights"][0], lights["lights"][1]});
    capture("only two lights", &two, "", nullptr, {"needs at least 3 lights, got 2"});
  }
  capture("invalid JSON", nullptr, "{\"lights\": [", nullptr, {"lights.json"});
  capture("nested 100000 deep", nullptr, std::string(100000, '[') + std::string(100000, ']'), nullptr, {"lights.json"});
  capture("an empty lights.json", nullptr, "", nullptr, {"lights.json"});
  capture("a truncated photo", &lights, "", [](const fs::path& f) {
    const std::string b = readText(f / "photo_2.png");
    writeBytes(f / "photo_2.png", b.substr(0, b.size() / 2));
  }, {"photo_2.png"});
  capture("a photo of another size", &lights, "", [](const fs::path& f) {
    writeImageFile(f / "photo_5.png", cv::Mat(10, 12, CV_32FC3, cv::Scalar(0.5, 0.5, 0.5)), {});
  }, {"photo_5.png"});
  capture("a photo that is a folder", &lights, "", [](const fs::path& f) {
    fs::remove(f / "photo_4.png");
    fs::create_directories(f / "photo_4.png");
  }, {"photo_4.png"});
  // DiLiGenT folders: filenames.txt, light_directions.txt, light_intensities.txt.
  auto diligent = [&](const std::string& what, const std::string& names, const std::string& dirs, const std::string& intens,
                      std::vector<std::string> culprit) {
    const fs::path folder = dir / ("dil" + std::to_string(n++));
    fs::create_directories(folder);
    for (int i = 0; i < 4; ++i) fs::copy_file(example / ("photo_" + std::to_string(i) + ".png"), folder / ("p" + std::to_string(i) + ".png"));
    writeBytes(folder / "filenames.txt", names);
    writeBytes(folder / "light_directions.txt", dirs);
    if (!intens.empty()) writeBytes(folder / "light_intensities.txt", intens);
    cases.push_back({"DiLiGenT: " + what, {(presets() / "capture.json").string(), "--set", "photos.path=" + folder.string()},
                     std::move(culprit), 1});
  };
  const std::string names = "p0.png\np1.png\np2.png\np3.png\n";
  const std::string dirs = "0.5 0 0.866\n0 0.5 0.866\n-0.5 0 0.866\n0 -0.5 0.866\n";
  diligent("fewer directions than images", names, "0.5 0 0.866\n0 0.5 0.866\n", "", {"light_directions.txt"});
  diligent("a direction that is not a number", names, "0.5 0 0.866\nzero 0.5 0.866\n-0.5 0 0.866\n0 -0.5 0.866\n", "", {"light_directions.txt"});
  diligent("a NaN direction", names, "0.5 0 0.866\nnan 0.5 0.866\n-0.5 0 0.866\n0 -0.5 0.866\n", "", {"light_directions.txt"});
  diligent("two numbers on a line", names, "0.5 0 0.866\n0 0.5\n-0.5 0 0.866\n0 -0.5 0.866\n", "", {"light_directions.txt"});
  diligent("a missing image", "p0.png\np1.png\np2.png\nabsent.png\n", dirs, "", {"absent.png"});
  diligent("intensities for three of four", names, dirs, "1 1 1\n1 1 1\n1 1 1\n", {"light_intensities.txt"});
  diligent("a zero intensity", names, dirs, "1 1 1\n0 0 0\n1 1 1\n1 1 1\n", {"light_intensities.txt"});
  diligent("binary garbage for directions", names, std::string("\0\x01\x02\xff", 4), "", {"light_directions.txt"});
  diligent("an empty filenames.txt", "", dirs, "", {"filenames.txt"});
  return cases;
}

std::vector<BadInputCase> meshCases(const fs::path& dir) {
  fs::create_directories(dir);
  const std::string graph = (dir / "mesh.json").string();
  std::ofstream(graph) << R"({"format":"skingraph","version":2,"nodes":[
    {"id":"load","type":"LoadMesh","params":{"path":"input.obj"}},
    {"id":"bake","type":"TangentBake","params":{}},
    {"id":"save","type":"SaveMesh","params":{"path":"out.glb"}}],
   "links":[{"from":"load.mesh","to":"bake.mesh"},{"from":"bake.mesh","to":"save.mesh"}]})";
  std::vector<BadInputCase> cases;
  auto add = [&](const std::string& what, const std::string& file, const std::string& bytes, std::vector<std::string> culprit = {}) {
    writeBytes(dir / file, bytes);
    culprit.insert(culprit.begin(), file);
    cases.push_back({"mesh: " + what, {graph, "--set", "load.path=" + (dir / file).string()}, std::move(culprit), 1});
  };
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\n";
  const std::string plyHeader = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                                "property float s\nproperty float t\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string plyBody = "0 0 0 0 0\n1 0 0 1 0\n1 1 0 1 1\n0 1 0 0 1\n3 0 1 2\n3 0 2 3\n";
  add("OBJ without UVs", "nouv.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", {"UV"});
  add("OBJ with lines only", "lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nl 1 2\n");
  add("OBJ with a NaN vertex", "nan.obj", "v 0 0 0\nv 1 0 0\nv 0 nan 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n", {"non-finite"});
  add("OBJ with an index out of range", "range.obj", obj + "f 1/1 2/2 99/3\n");
  add("OBJ of garbage", "junk.obj", "\x01\x02\x03 definitely not a mesh \xff\xfe\n");
  add("an empty OBJ", "empty.obj", "");
  add("OBJ cut in half", "cut.obj", obj.substr(0, obj.size() / 2));
  add("PLY declaring 2e9 vertices", "huge.ply",
      "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n" + std::string(16, '\0'),
      {"2000000000"});
  add("PLY with a negative count", "neg.ply", "ply\nformat ascii 1.0\nelement vertex -5\nproperty float x\nend_header\n", {"count"});
  add("PLY without end_header", "open.ply", "ply\nformat ascii 1.0\nelement vertex 3\n" + std::string(70000, 'x'), {"end_header"});
  add("PLY cut in the body", "cutbody.ply", plyHeader + plyBody.substr(0, 20));
  add("PLY with a face index out of range", "faceidx.ply", plyHeader + "0 0 0 0 0\n1 0 0 1 0\n1 1 0 1 1\n0 1 0 0 1\n3 0 1 7\n3 0 2 3\n");
  add("PLY with an unknown format", "format.ply", "ply\nformat utf8 9.0\nelement vertex 1\nproperty float x\nend_header\n0\n");
  add("a GLB of garbage", "junk.glb", "glTF\x02\0\0\0 then nothing sensible");
  add("a glTF with bad JSON", "bad.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"meshes\": [");
  add("an FBX of garbage", "junk.fbx", std::string(200, '\x7f'));
  cases.push_back({"mesh: missing", {graph, "--set", "load.path=" + (dir / "absent.obj").string()}, {"absent.obj"}, 1});
  cases.push_back({"mesh: /dev/zero", {graph, "--set", "load.path=/dev/zero"}, {"/dev/zero", "not a regular file"}, 1});
  ::mkfifo((dir / "fifo.ply").c_str(), 0644);
  cases.push_back({"mesh: a FIFO", {graph, "--set", "load.path=" + (dir / "fifo.ply").string()}, {"fifo.ply", "not a regular file"}, 1});
  fs::create_directories(dir / "folder.obj");
  cases.push_back({"mesh: a folder", {graph, "--set", "load.path=" + (dir / "folder.obj").string()}, {"folder.obj"}, 1});
  return cases;
}

}  // namespace skg::test
