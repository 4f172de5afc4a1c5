// libFuzzer: bytes as a graph file, through what loadGraph does after reading
// (depth check, parse, chained upgrade, typed checks, links, cycle check) and
// what presets, flattening graph instances and saving do with the result. The only acceptable failure is
// a GraphError: any other exception, a crash or a sanitizer report is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "BuiltinNodes.h"
#include "graph_runtime/Runtime.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const skg::NodeRegistry registry = [] {
    skg::NodeRegistry r;
    skg::registerBuiltinNodes(r);
    return r;
  }();
  try {
    const auto doc = skg::parseJsonDocument(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.json");
    skg::Graph g = skg::graphFromJson(doc, registry, "fuzz.json");
    (void)skg::presetInfo(g, "fuzz.json");
    (void)g.upstream(g.sinks());
    (void)skg::flattenInstances(g).nodes().size();
    (void)skg::graphToJson(g).dump();
  } catch (const skg::GraphError&) {
  }
  return 0;
}
