// kill -9 at random moments while SaveImage and SaveMesh write: the final
// path holds the old file or the whole new one, byte for byte, after every
// kill, and the next process's sweep removes what the killed one left.
//
// All OpenImageIO work happens in forked children: the parent process never
// starts OpenImageIO's or OpenEXR's thread pools, which a forked child would
// inherit without their threads.
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <iostream>

#include <gtest/gtest.h>

#include "export/GltfWriter.h"
#include "io/ImageFile.h"
#include "mesh/DefaultHead.h"
#include "mesh/MeshFile.h"
#include "mesh/TangentBake.h"
#include "support/KillTrials.h"
#include "support/TestPaths.h"

using namespace skg;
namespace fs = std::filesystem;

namespace {

// Runs `work` in a child process and waits: exit 0 expected.
void inChild(const std::function<void()>& work) {
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    try {
      work();
    } catch (const std::exception& e) {
      std::cerr << e.what() << "\n";
      ::_exit(1);
    }
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
}

cv::Mat normalsImage(int size, float tilt) {
  cv::Mat m(size, size, CV_32FC3);
  for (int r = 0; r < size; ++r)
    for (int c = 0; c < size; ++c) {
      const float x = tilt * std::sin(0.05f * c), y = tilt * std::cos(0.03f * r);
      m.at<cv::Vec3f>(r, c) = cv::Vec3f(x, y, std::sqrt(1.0f - x * x - y * y));
    }
  return m;
}

// A writer of the old (false) or new (true) content, its data made once.
using Writer = std::function<void(const fs::path&)>;
using MakeWriter = std::function<Writer(bool fresh)>;

// Old file in place, a child rewriting the new one until killed, 20 times.
// The references are written under the target's own name (in folders of
// their own): a file may name itself inside (a glTF's node and mesh names).
void killWhileWriting(const fs::path& dir, const std::string& name, int maxDelayMs, const MakeWriter& makeWriter) {
  fs::create_directories(dir / "old");
  fs::create_directories(dir / "new");
  inChild([&] { makeWriter(false)(dir / "old" / name); });
  inChild([&] { makeWriter(true)(dir / "new" / name); });
  const std::string oldBytes = test::readText(dir / "old" / name), newBytes = test::readText(dir / "new" / name);
  ASSERT_NE(oldBytes, newBytes);
  const fs::path out = dir / "out";
  fs::create_directories(out);
  const fs::path target = out / name;
  test::writeBytes(target, oldBytes);
  int sawNew = 0;
  const test::KillTrialCounts counts = test::runKillTrials(
      20, out,
      [&]() -> std::function<void()> {
        Writer write = makeWriter(true);
        return [write, target] { write(target); };
      },
      [&](int trial) {
        const std::string now = test::readText(target);
        EXPECT_TRUE(now == oldBytes || now == newBytes) << name << ", trial " << trial << ": " << now.size() << " bytes, neither file";
        sawNew += now == newBytes;
        test::writeBytes(target, oldBytes);
      },
      7, maxDelayMs);
  EXPECT_EQ(counts.trials, 20);
  EXPECT_GE(counts.killedMidWrite, 5) << "the kills must land in writes for this test to mean anything";
  EXPECT_EQ(counts.leftAfterSweep, 0);
  std::cout << name << ": " << counts.killedMidWrite << " of 20 kills landed mid-write, " << sawNew
            << " after a whole new file; the old or the new file every time\n";
}

}  // namespace

TEST(KillDuringWrite, SaveImageLeavesTheOldOrTheWholeNewExrAndPng) {
  test::TempDir dir;
  for (const char* name : {"normals.exr", "normals.png"}) {
    killWhileWriting(dir.path(), name, 200, [](bool fresh) -> Writer {
      ImageWriteOptions o;
      o.isData = true;
      return [o, image = normalsImage(768, fresh ? 0.4f : 0.2f)](const fs::path& p) { writeImageFile(p, image, o); };
    });
  }
}

TEST(KillDuringWrite, SaveMeshLeavesTheOldOrTheWholeNewGlb) {
  test::TempDir dir;
  // Both meshes built here, once: each trial's writer runs in a child process.
  HeadOptions larger;
  larger.scale = 1.1f;
  const MeshData oldHead = makeDefaultHead(), newHead = makeDefaultHead(larger);
  killWhileWriting(dir.path(), "head.glb", 40, [&](bool fresh) -> Writer {
    const MeshData& head = fresh ? newHead : oldHead;
    return [&head](const fs::path& p) { writeGltf(p, head, {}); };
  });
}
