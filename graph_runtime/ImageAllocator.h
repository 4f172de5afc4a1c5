#pragma once
// Where image buffers come from: a cv::MatAllocator that serves large
// blocks from a pool of huge-page mappings and keeps freed blocks for the
// next image of that size.
//
// Why: on these VMs the first touch of fresh memory costs about 2.8 ms per
// MiB (a 4 KiB page fault each, measured: 280 ms to allocate and fill a
// 100 MiB block, 2.5 ms to fill it again), a hundred times the cost of
// writing it. A 4096x2048 normal map is 96 MiB and a cook of the default
// face allocates several gigabytes of them over its life, so with the
// system allocator the cook spent more time in page faults than in its
// algorithms. Two things remove that:
//  - transparent huge pages (madvise): one fault per 2 MiB, half the cost of
//    first touch;
//  - recycling: a freed block of 1 MiB or more is kept, and the next request
//    that fits it (at most a quarter larger) reuses it with no fault at all.
// The pool keeps at most `retainedBytes` (default 256 MiB) of freed blocks;
// past that the least recently freed are unmapped, so what the pool holds
// on to is bounded whatever the cook does. trim() returns them all.
//
// Thread-safe; small blocks go to cv::fastMalloc as before. Not installed
// in AddressSanitizer builds (ASan does not track mmap()ed blocks). Installed as
// OpenCV's default allocator by installImageAllocator() (Memory.h's
// tuneAllocatorForLargeImages() calls it), so every cv::Mat made after that
// uses it; matrices made before keep their allocator.

#include <cstddef>

namespace skg {

struct ImageAllocatorStats {
  std::size_t mappedBytes = 0;    // live and pooled blocks
  std::size_t retainedBytes = 0;  // pooled (freed, kept for reuse)
  std::size_t reuses = 0;         // requests served from the pool
  std::size_t maps = 0;           // requests that mapped fresh memory
};

// Installs the allocator (once; later calls only change the retention).
void installImageAllocator(std::size_t retainedBytes = 256u << 20);
// Unmaps every pooled block.
void trimImageAllocator();
ImageAllocatorStats imageAllocatorStats();

}  // namespace skg
