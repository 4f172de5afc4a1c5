#include "Memory.h"

#include "ImageAllocator.h"

#include <cstdlib>  // defines __GLIBC__ on glibc

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace skg {

void tuneAllocatorForLargeImages() {
  installImageAllocator();
#if defined(__GLIBC__)
  // The threshold cannot be raised past 32 MiB, so large blocks are taken
  // off mmap altogether; the heap keeps what is freed (no trimming).
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
}

}  // namespace skg
