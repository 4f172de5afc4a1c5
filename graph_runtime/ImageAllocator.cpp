#include "ImageAllocator.h"

#include <sys/mman.h>

#include <cstdint>
#include <mutex>
#include <new>
#include <vector>

#include <opencv2/core.hpp>

namespace skg {
namespace {

constexpr std::size_t kHugePage = std::size_t(2) << 20;
constexpr std::size_t kPooledFrom = std::size_t(1) << 20;  // smaller blocks: cv::fastMalloc

std::size_t roundUp(std::size_t n, std::size_t to) { return (n + to - 1) / to * to; }

// Blocks of 1 MiB and more, mapped 2 MiB-aligned so the kernel can back them
// with huge pages, and kept after release for the next request they fit.
class LargeBlockPool {
public:
  void* take(std::size_t bytes) {
    const std::size_t need = roundUp(bytes, kHugePage);
    {
      std::lock_guard lock(mutex_);
      // The smallest kept block that fits without wasting more than a quarter.
      std::size_t best = free_.size();
      for (std::size_t i = 0; i < free_.size(); ++i)
        if (free_[i].capacity >= need && free_[i].capacity <= need + need / 4 &&
            (best == free_.size() || free_[i].capacity < free_[best].capacity))
          best = i;
      if (best != free_.size()) {
        void* p = free_[best].address;
        retained_ -= free_[best].capacity;
        free_.erase(free_.begin() + static_cast<std::ptrdiff_t>(best));
        ++reuses_;
        return p;
      }
      // Nothing fits: give back kept blocks first, oldest first, so fresh
      // mappings and kept ones together stay within the retention.
      while (!free_.empty() && retained_ + need > retainLimit_) unmapOldestLocked();
      ++maps_;
      mapped_ += need;
    }
    return mapAligned(need);
  }

  void give(void* address, std::size_t bytes) {
    const std::size_t capacity = roundUp(bytes, kHugePage);
    std::lock_guard lock(mutex_);
    free_.push_back({address, capacity});
    retained_ += capacity;
    while (retained_ > retainLimit_ && !free_.empty()) unmapOldestLocked();
  }

  void setRetention(std::size_t bytes) {
    std::lock_guard lock(mutex_);
    retainLimit_ = bytes;
    while (retained_ > retainLimit_ && !free_.empty()) unmapOldestLocked();
  }

  void trim() {
    std::lock_guard lock(mutex_);
    while (!free_.empty()) unmapOldestLocked();
  }

  ImageAllocatorStats stats() const {
    std::lock_guard lock(mutex_);
    return {mapped_, retained_, reuses_, maps_};
  }

private:
  struct Block {
    void* address;
    std::size_t capacity;
  };

  static void* mapAligned(std::size_t bytes) {
    // Over-map by one huge page and cut both ends off at 2 MiB boundaries.
    const std::size_t span = bytes + kHugePage;
    void* raw = mmap(nullptr, span, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (raw == MAP_FAILED) throw std::bad_alloc();
    const auto start = reinterpret_cast<std::uintptr_t>(raw);
    const std::uintptr_t aligned = roundUp(start, kHugePage);
    if (aligned > start) munmap(raw, aligned - start);
    const std::uintptr_t end = aligned + bytes;
    if (start + span > end) munmap(reinterpret_cast<void*>(end), start + span - end);
    void* p = reinterpret_cast<void*>(aligned);
    madvise(p, bytes, MADV_HUGEPAGE);  // advice: without THP it is a no-op
    return p;
  }

  void unmapOldestLocked() {
    const Block b = free_.front();
    free_.erase(free_.begin());
    retained_ -= b.capacity;
    mapped_ -= b.capacity;
    munmap(b.address, b.capacity);
  }

  mutable std::mutex mutex_;
  std::vector<Block> free_;  // oldest first
  std::size_t retainLimit_ = 0, retained_ = 0, mapped_ = 0, reuses_ = 0, maps_ = 0;
};

LargeBlockPool& pool() {
  static LargeBlockPool* p = new LargeBlockPool;  // outlives every cv::Mat
  return *p;
}

// OpenCV's allocator contract: lay out the steps (dense rows unless the
// caller gave its own data and steps), allocate, and describe the block in a
// UMatData that deallocate() gets back when the last reference goes.
class PooledMatAllocator final : public cv::MatAllocator {
public:
  cv::UMatData* allocate(int dims, const int* sizes, int type, void* data0, size_t* step, cv::AccessFlag,
                         cv::UMatUsageFlags) const override {
    std::size_t total = CV_ELEM_SIZE(type);
    for (int i = dims - 1; i >= 0; --i) {
      if (step) {
        if (data0 && step[i] != cv::Mat::AUTO_STEP) total = step[i];
        else step[i] = total;
      }
      total *= static_cast<std::size_t>(sizes[i]);
    }
    auto* u = new cv::UMatData(this);
    u->size = total;
    if (data0) {
      u->data = u->origdata = static_cast<uchar*>(data0);
      u->flags |= cv::UMatData::USER_ALLOCATED;
    } else {
      try {
        u->data = u->origdata = static_cast<uchar*>(total >= kPooledFrom ? pool().take(total) : cv::fastMalloc(total));
      } catch (...) {
        delete u;
        throw;
      }
    }
    return u;
  }

  bool allocate(cv::UMatData* u, cv::AccessFlag, cv::UMatUsageFlags) const override { return u != nullptr; }

  void deallocate(cv::UMatData* u) const override {
    if (!u) return;
    if (!(u->flags & cv::UMatData::USER_ALLOCATED) && u->origdata) {
      if (u->size >= kPooledFrom) pool().give(u->origdata, u->size);
      else cv::fastFree(u->origdata);
    }
    delete u;
  }
};

}  // namespace

// Under AddressSanitizer the pool stays out: its blocks are mmap()ed, which
// ASan does not track, so overruns of image buffers would go unseen.
#if defined(__SANITIZE_ADDRESS__)
#define SKG_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SKG_ASAN 1
#endif
#endif

void installImageAllocator(std::size_t retainedBytes) {
#ifdef SKG_ASAN
  (void)retainedBytes;
  return;
#endif
  pool().setRetention(retainedBytes);
  static const bool installed = [] {
    static PooledMatAllocator* allocator = new PooledMatAllocator;  // never destroyed: matrices may outlive main()
    cv::Mat::setDefaultAllocator(allocator);
    return true;
  }();
  (void)installed;
}

void trimImageAllocator() { pool().trim(); }

ImageAllocatorStats imageAllocatorStats() { return pool().stats(); }

}  // namespace skg
