#include "InstallLayout.h"

#include <cstdlib>

namespace skg {

namespace fs = std::filesystem;

fs::path executablePath() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : self;
}

fs::path installedPresetDir(const fs::path& executable) {
  return executable.parent_path().parent_path() / "share" / "skingraph" / "presets";
}

fs::path imageCodecModulePath() {
  if (const char* env = std::getenv("SKINGRAPH_IMAGE_CODEC"); env && *env) return fs::path(env);
  const fs::path self = executablePath();
  std::error_code ec;
  if (!self.empty()) {
    const fs::path installed = self.parent_path().parent_path() / "lib" / "skingraph" / "skingraph_image_codec.so";
    if (fs::exists(installed, ec)) return installed;
  }
  return fs::path(SKINGRAPH_BUILD_IMAGE_CODEC);
}

fs::path shippedPresetDir() {
  const fs::path self = executablePath();
  std::error_code ec;
  if (!self.empty()) {
    const fs::path installed = installedPresetDir(self);
    if (fs::is_directory(installed, ec)) return installed;
    // A build-tree binary: SKINGRAPH_BUILD_DIR is this build's folder.
    const fs::path rel = self.lexically_relative(fs::path(SKINGRAPH_BUILD_DIR));
    if (!rel.empty() && *rel.begin() != "..") return fs::path(SKINGRAPH_SOURCE_PRESET_DIR);
    return installed;  // an installed binary without its presets: its own place, reported missing
  }
  return fs::path(SKINGRAPH_SOURCE_PRESET_DIR);
}

}  // namespace skg
