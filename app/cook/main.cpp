// skingraph-cook: cooks a SkinGraph graph headless (no display, no Qt).
#include <iostream>

#include "BuiltinNodes.h"
#include "CookRunner.h"
#include "graph_runtime/Memory.h"

int main(int argc, char** argv) {
  skg::tuneAllocatorForLargeImages();
  std::vector<std::string> args(argv + 1, argv + argc);
  skg::CookCommandLine cl;
  try {
    cl = skg::parseCookCommandLine(args);
  } catch (const std::invalid_argument& e) {
    std::cerr << "skingraph-cook: " << e.what() << "\n\n" << skg::cookUsage();
    return skg::kCookInvalid;
  }
  skg::NodeRegistry registry;
  skg::registerBuiltinNodes(registry);
  return skg::runCook(cl, registry, std::cout, std::cerr);
}
