// skingraph-cook: cooks a SkinGraph graph headless (no display, no Qt).
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include <unistd.h>

#include "BuiltinNodes.h"
#include "CookRunner.h"
#include "FarmDispatch.h"
#include "ProcessResources.h"
#include "graph_runtime/Memory.h"

int main(int argc, char** argv) {
  skg::tuneAllocatorForLargeImages();
  std::vector<std::string> args(argv + 1, argv + argc);
  skg::CookCommandLine cl;
  try {
    cl = skg::parseCookCommandLine(args);
  } catch (const std::invalid_argument& e) {
    std::cerr << "skingraph-cook: " << e.what() << "\n\n" << skg::cookUsage();
    return skg::reportInvalidCommandLine(args, e.what(), std::cerr);
  }
  // A terminal gets live progress lines; a log or a pipe gets timed lines.
  const char* term = std::getenv("TERM");
  cl.terminal = ::isatty(STDOUT_FILENO) && !(term && std::string(term) == "dumb");
  skg::NodeRegistry registry;
  skg::registerBuiltinNodes(registry);
  const int code = cl.dispatch.empty() ? skg::runCook(cl, registry, std::cout, std::cerr)
                                       : skg::runDispatch(cl, registry, std::cout, std::cerr);
  skg::releaseProcessResources();
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
#if defined(__SANITIZE_ADDRESS__)
  return code;  // LeakSanitizer checks from an exit handler
#else
  // Every file and the report are written (atomically) and the streams
  // flushed: what is left is the static teardown of third-party libraries
  // (TBB's market, OpenImageIO's pool, Mesa, LLVM), which cannot change the
  // result and, racing their own threads, can only turn exit code 0 into an
  // abort. A pipeline reads the exit code, so the cook ends here.
  std::_Exit(code);
#endif
}
