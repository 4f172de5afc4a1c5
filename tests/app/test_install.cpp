// The installed SkinGraph: `cmake --install` into a temporary prefix, moved
// elsewhere, cooks a preset by name from its own share/ folder; the Debian
// package from `cpack -G DEB` declares its dependencies and unpacks to a
// working cook. Neither may reach back into the source tree.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/TestPaths.h"

using namespace skg;
namespace fs = std::filesystem;

namespace {

bool startsWith(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

// Cooks the nose preset by name with the cook at `bin` and checks it came from `share`.
void cookPresetByName(const fs::path& bin, const fs::path& share, const test::TempDir& dir) {
  const std::string cook = "'" + (bin / "skingraph-cook").string() + "'";
  auto r = test::runCommand("cd '" + dir.path().string() + "' && " + cook + " --list-presets");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find((share / "skingraph/presets/regions/nose.json").string()), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find(SKINGRAPH_PRESETS), std::string::npos) << "the source tree's presets are out of reach: " << r.output;
  r = test::runCommand("cd '" + dir.path().string() + "' && " + cook + " nose --proxy 0.25 --output-dir out --report report.json");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const auto report = nlohmann::json::parse(test::readText(dir / "report.json"));
  EXPECT_TRUE(startsWith(report["provenance"]["graph"].get<std::string>(), share.string())) << report["provenance"].dump();
  EXPECT_TRUE(fs::exists(dir / "out" / "nose_grown.png"));
  r = test::runCommand(cook + " --version");
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_TRUE(startsWith(r.output, "skingraph-cook ")) << r.output;
}

}  // namespace

TEST(Install, APrefixIsRelocatableAndCooksAPresetByName) {
  test::TempDir dir;
  auto r = test::runCommand("cmake --install '" SKINGRAPH_BUILD_ROOT "' --prefix '" + (dir / "prefix").string() + "'");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  fs::rename(dir / "prefix", dir / "moved");  // found relative to the binary, not where it was installed
  const fs::path root = dir / "moved";
  for (const char* f : {"bin/skingraph", "bin/skingraph-cook", "bin/skingraph-mesh-import", "share/skingraph/presets/full_face.json",
                        "share/applications/skingraph.desktop", "share/icons/hicolor/scalable/apps/skingraph.svg",
                        "share/doc/skingraph/README.md", "share/doc/skingraph/pipelines.md"})
    EXPECT_TRUE(fs::exists(root / f)) << f;
  cookPresetByName(root / "bin", root / "share", dir);
  if (test::runCommand("command -v desktop-file-validate").exitCode == 0) {
    r = test::runCommand("desktop-file-validate '" + (root / "share/applications/skingraph.desktop").string() + "'");
    EXPECT_EQ(r.exitCode, 0) << r.output;
  }
}

TEST(Install, TheDebianPackageDeclaresItsDependenciesAndUnpacksToAWorkingCook) {
  if (test::runCommand("command -v cpack && command -v dpkg-deb").exitCode != 0) GTEST_SKIP() << "cpack or dpkg-deb absent";
  test::TempDir dir;
  auto r = test::runCommand("cd '" + dir.path().string() + "' && cpack -G DEB --config '" SKINGRAPH_BUILD_ROOT "/CPackConfig.cmake' -B pkg");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  fs::path deb;
  for (const auto& e : fs::directory_iterator(dir / "pkg"))
    if (e.path().extension() == ".deb") deb = e.path();
  ASSERT_FALSE(deb.empty()) << r.output;
  r = test::runCommand("dpkg-deb -f '" + deb.string() + "' Package Depends");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("Package: skingraph"), std::string::npos) << r.output;
  // Linked libraries come from dpkg-shlibdeps; run-time loaded ones are declared by hand.
  for (const char* dep : {"libopencv-core", "libopenimageio", "libqt6widgets6", "libtbb", "libassimp", "libosmesa6", "libegl-mesa0",
                          "qt6-qpa-plugins"})
    EXPECT_NE(r.output.find(dep), std::string::npos) << dep << " in " << r.output;
  r = test::runCommand("dpkg-deb -c '" + deb.string() + "'");
  for (const char* f : {"./usr/bin/skingraph-cook", "./usr/share/skingraph/presets/regions/nose.json", "./usr/share/applications/skingraph.desktop"})
    EXPECT_NE(r.output.find(f), std::string::npos) << f;
  r = test::runCommand("dpkg-deb -x '" + deb.string() + "' '" + (dir / "root").string() + "'");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  cookPresetByName(dir / "root/usr/bin", dir / "root/usr/share", dir);
}
