#pragma once
// Process-wide resources that node computes start lazily: the headless GL
// context and its renderer (LafortuneView), and OpenEXR's worker threads
// (every EXR read or write through OpenImageIO).
//
// Why programs release them explicitly: left to static destruction, they are
// torn down in whatever order the libraries registered their exit handlers,
// while those libraries' own threads (llvmpipe's rasterisers, IlmThread's
// pool) may still be alive: Mesa's EGL frees its displays from an atexit
// handler registered after our session was constructed, so it runs first,
// and OpenImageIO works around exit-time races in OpenEXR's pool before 3.1.8
// (Debian 12 ships 3.1.5). A cook that had written every file and its report
// once aborted in CI with "double free or corruption" during exit. Releasing
// here, on the calling thread, while every library is whole, stops those
// threads in a known order.

namespace skg {

// Idempotent; node computes started afterwards recreate what they need.
// Call from the thread that owns the program (main), with no cook running.
void releaseProcessResources();

}  // namespace skg
