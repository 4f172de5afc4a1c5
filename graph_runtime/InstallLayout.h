#pragma once
// Where SkinGraph's shipped files are, for a binary run from the build tree
// or from an installed prefix (cmake --install, the .deb; docs/install.md).
//
// An installed binary lives in <prefix>/bin and finds the presets in
// <prefix>/share/skingraph/presets, relative to itself, so a prefix can be
// moved or unpacked anywhere. Only a binary inside this project's build
// folder falls back to the source tree's presets/: an installed copy never
// reads the checkout it was built from.

#include <filesystem>

namespace skg {

// The running program (/proc/self/exe); empty when it cannot be read.
std::filesystem::path executablePath();
// The shipped presets folder as above (the installed one, or the source
// tree's for a build-tree binary); may not exist if neither does.
std::filesystem::path shippedPresetDir();
// The installed layout's presets folder for a binary at `executable`.
std::filesystem::path installedPresetDir(const std::filesystem::path& executable);
// The image codec module (nodes/io/ImageCodec.h): $SKINGRAPH_IMAGE_CODEC, else
// <prefix>/lib/skingraph/skingraph_image_codec.so beside an installed binary,
// else the one this build made.
std::filesystem::path imageCodecModulePath();

}  // namespace skg
