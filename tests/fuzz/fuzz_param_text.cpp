// libFuzzer: `--set NODE.PARAM=TEXT` values. The first two bytes pick a node
// type and one of its parameters; the rest is the text, parsed by the
// parameter's type as skingraph-cook does. Only a ParamError may come out.
#include <cstddef>
#include <cstdint>
#include <string>

#include "BuiltinNodes.h"
#include "graph_runtime/Runtime.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const skg::NodeRegistry registry = [] {
    skg::NodeRegistry r;
    skg::registerBuiltinNodes(r);
    return r;
  }();
  static const std::vector<const skg::ParamSpec*> specs = [] {
    std::vector<const skg::ParamSpec*> all;
    for (const std::string& name : registry.typeNames())
      for (const skg::ParamSpec& p : registry.get(name).params) all.push_back(&p);
    return all;
  }();
  if (size < 2 || specs.empty()) return 0;
  const skg::ParamSpec& spec = *specs[(data[0] | (data[1] << 8)) % specs.size()];
  const std::string text(reinterpret_cast<const char*>(data + 2), size - 2);
  try {
    const skg::ParamValue v = skg::paramFromText(spec, text);
    skg::validateParam(spec, v);
    // Text and path parameters accept any bytes (file names are bytes);
    // JSON output escapes what is not UTF-8, as reports do.
    nlohmann::json j = skg::paramToJson(v);
    skg::escapeInvalidUtf8InPlace(j);
    (void)j.dump();
  } catch (const skg::ParamError&) {
  }
  return 0;
}
