#pragma once
// What build of SkinGraph this is: `--version` on every binary and the
// provenance in cook reports.

#include <string>
#include <string_view>

namespace skg {

// The release version, CMake's project(VERSION), e.g. "0.1.0".
std::string_view skingraphVersion();
// `git describe --always --dirty --tags` of the checkout it was built from
// (e.g. "c1d77c2-dirty"), or empty when it was built from a source archive.
std::string_view skingraphGitDescribe();

// "0.1.0 (git c1d77c2)", or "0.1.0" without a checkout.
inline std::string skingraphVersionLine() {
  std::string line(skingraphVersion());
  if (!skingraphGitDescribe().empty()) line += " (git " + std::string(skingraphGitDescribe()) + ")";
  return line;
}

}  // namespace skg
