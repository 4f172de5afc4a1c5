// Loads the image codec module (ImageCodec.h) on first use.
#include <dlfcn.h>

#include <atomic>
#include <mutex>
#include <stdexcept>

#include "ImageCodec.h"
#include "graph_runtime/InstallLayout.h"

namespace skg {
namespace {

std::once_flag loadOnce;
std::atomic<const ImageCodec*> loaded{nullptr};
std::string loadError;

void load() {
  const std::filesystem::path module = imageCodecModulePath();
  // RTLD_NODELETE: the module and OpenImageIO stay until the process ends, so
  // their exit handlers and leak checks see them whole (ProcessResources.h).
  void* handle = ::dlopen(module.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
  if (!handle) {
    const char* why = ::dlerror();
    loadError = "the image codec module " + module.string() + " cannot be loaded (" + (why ? why : "unknown reason") +
                "); images cannot be read or written. Reinstall SkinGraph, or set SKINGRAPH_IMAGE_CODEC to the module";
    return;
  }
  using Entry = const ImageCodec* (*)();
  const auto entry = reinterpret_cast<Entry>(::dlsym(handle, "skingraph_image_codec"));
  if (!entry) {
    loadError = "the image codec module " + module.string() + " has no entry point skingraph_image_codec";
    return;
  }
  loaded = entry();
}

}  // namespace

const ImageCodec& imageCodec() {
  std::call_once(loadOnce, load);
  const ImageCodec* codec = loaded.load();
  if (!codec) throw std::runtime_error(loadError);
  return *codec;
}

bool imageCodecLoaded() { return loaded.load() != nullptr; }

}  // namespace skg
