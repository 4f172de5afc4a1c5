// loadMeshFile's child-process import (nodes/mesh/MeshImportProcess.h): the
// real helper gives what the in-process import gives, and whatever the
// importer does — crash, hang, flood, garbage — comes back as an error naming
// the file while this process carries on.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <cstdlib>
#include <fstream>

#include "mesh/MeshFile.h"
#include "support/TestPaths.h"

using namespace skg;
namespace fs = std::filesystem;

namespace {

const char* kQuadObj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\n";

// Points loadMeshFile at a stand-in importer (a shell script) for one test.
struct FakeImporter {
  fs::path script;
  FakeImporter(const test::TempDir& dir, const std::string& body) : script(dir / "fake-importer.sh") {
    std::ofstream(script) << "#!/bin/sh\n" << body << "\n";
    ::chmod(script.c_str(), 0755);
    setenv("SKINGRAPH_MESH_IMPORTER", script.c_str(), 1);
  }
  ~FakeImporter() { unsetenv("SKINGRAPH_MESH_IMPORTER"); }
};

std::string errorOf(const fs::path& mesh, const MeshImportLimits& limits = {}) {
  try {
    loadMeshFile(mesh, {}, limits);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(MeshImportProcess, TheHelperIsFoundAndGivesWhatTheInProcessImportGives) {
  ASSERT_FALSE(meshImporterPath().empty()) << "skingraph-mesh-import is built beside the tests";
  test::TempDir dir;
  std::ofstream(dir / "quad.obj") << kQuadObj;
  const MeshData a = loadMeshFile(dir / "quad.obj", {}), b = importMeshInProcess(dir / "quad.obj", {});
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.uvs, b.uvs);
  EXPECT_EQ(a.triangles, b.triangles);
  if (!test::sharedData().empty() && fs::exists(test::sharedData() / "heads/LeePerrySmith/LeePerrySmith.glb")) {
    MeshLoadOptions o;
    o.flipV = true;
    o.centre = true;
    o.scale = 0.025f;
    const auto lee = test::sharedData() / "heads/LeePerrySmith/LeePerrySmith.glb";
    const MeshData c = loadMeshFile(lee, o), d = importMeshInProcess(lee, o);
    EXPECT_EQ(c.positions, d.positions) << "options travel to the helper";
    EXPECT_EQ(c.normals, d.normals);
    EXPECT_EQ(c.uvs, d.uvs);
  }
}

TEST(MeshImportProcess, TheFuzzersHeapCorruptingInputIsAnErrorNamingTheFile) {
  // An OBJ's text in a file named .gltf corrupted Assimp 5.2's heap (fuzz_mesh_file).
  const std::string bytes = test::readText(test::fixtures().parent_path() / "fuzz/regressions/mesh-obj-text-named-gltf-heap-corruption");
  ASSERT_FALSE(bytes.empty());
  test::TempDir dir;
  test::writeBytes(dir / "damaged.gltf", bytes.substr(1));  // the first byte picked the extension
  for (int i = 0; i < 20; ++i) {
    const std::string e = errorOf(dir / "damaged.gltf");
    ASSERT_NE(e, "") << "a damaged file is an error";
    EXPECT_NE(e.find("damaged.gltf"), std::string::npos) << e;
  }
}

TEST(MeshImportProcess, ACrashingImporterIsAnErrorNamingTheFileAndTheSignal) {
  test::TempDir dir;
  std::ofstream(dir / "quad.obj") << kQuadObj;
  FakeImporter fake(dir, "kill -SEGV $$");
  const std::string e = errorOf(dir / "quad.obj");
  EXPECT_NE(e.find("quad.obj: the mesh importer (Assimp) crashed on this file with signal 11"), std::string::npos) << e;
}

TEST(MeshImportProcess, AHangingImporterIsStoppedAtTheTimeLimit) {
  test::TempDir dir;
  std::ofstream(dir / "quad.obj") << kQuadObj;
  FakeImporter fake(dir, "exec sleep 30");
  MeshImportLimits limits;
  limits.maxSeconds = 0.5;
  const auto start = std::chrono::steady_clock::now();
  const std::string e = errorOf(dir / "quad.obj", limits);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
  EXPECT_NE(e.find("--max-seconds"), std::string::npos) << e;
}

TEST(MeshImportProcess, CancellationStopsTheImporter) {
  test::TempDir dir;
  std::ofstream(dir / "quad.obj") << kQuadObj;
  FakeImporter fake(dir, "exec sleep 30");
  MeshImportLimits limits;
  int polls = 0;
  limits.poll = [&polls] {
    if (++polls == 4) throw std::logic_error("cancelled");
  };
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THROW(loadMeshFile(dir / "quad.obj", {}, limits), std::logic_error);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
}

TEST(MeshImportProcess, AFloodOrGarbageFromTheImporterIsRefused) {
  test::TempDir dir;
  std::ofstream(dir / "quad.obj") << kQuadObj;
  {
    FakeImporter fake(dir, "head -c 20000000 /dev/zero");
    MeshImportLimits limits;
    limits.maxBytes = 1e6;
    const std::string e = errorOf(dir / "quad.obj", limits);
    EXPECT_NE(e.find("--max-memory-gb"), std::string::npos) << e;
  }
  {
    FakeImporter fake(dir, "printf 'not a mesh at all'");
    EXPECT_NE(errorOf(dir / "quad.obj").find("reply is not a mesh"), std::string::npos);
  }
  {
    FakeImporter fake(dir, "printf 'SKGMESH1\\001\\002'");
    EXPECT_NE(errorOf(dir / "quad.obj").find("reply is damaged"), std::string::npos);
  }
  {
    FakeImporter fake(dir, "echo 'quad.obj: some reason' >&2; exit 1");
    EXPECT_EQ(errorOf(dir / "quad.obj"), "quad.obj: some reason") << "the importer's own message comes back";
  }
}
