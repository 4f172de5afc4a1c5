#pragma once
// Process-wide memory tuning for programs that handle large images.

namespace skg {

// glibc serves allocations above its mmap threshold (at most 32 MiB by
// default) with fresh mmap()s, so every 2048^2 float image a node allocates
// pays its page faults again, which on these VMs costs more than computing
// it (a 48 MiB normal map: ~100 ms of faults vs ~15 ms of work). Serving
// large blocks from the heap and not trimming it keeps freed image buffers
// mapped for the next allocation; the cache's byte budget bounds the total.
// Images themselves (cv::Mat) come from ImageAllocator.h's pool of
// huge-page blocks, which this installs. Call once at start-up, before
// threads are made; the mallopt part is a no-op off glibc.
void tuneAllocatorForLargeImages();

}  // namespace skg
