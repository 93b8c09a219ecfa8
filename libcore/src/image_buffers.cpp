// Large cv::Mat buffers from transparent huge pages, kept for reuse (memory_policy.hpp).
// A one-shot mien-stylize of a megapixel mapped 132 MB of fresh buffers in 33 000 faults of
// 4 KiB, about a third of its time on this class of VM; in 2 MiB pages a 4 MB image is 2 faults.
#include <sys/mman.h>

#include <cstdint>
#include <map>
#include <mutex>
#include <opencv2/core.hpp>

#include "mien/core/memory_policy.hpp"

namespace mien {
namespace {

constexpr std::size_t kHugePage = std::size_t(2) << 20;
constexpr std::size_t kSmallest = std::size_t(1) << 20;   // below: cv::fastMalloc
constexpr std::size_t kIdleLimit = std::size_t(1) << 30;  // idle bytes kept; above, unmapped

std::size_t round_up(std::size_t n, std::size_t to) { return (n + to - 1) / to * to; }

// A mapping of `size` bytes (a multiple of kHugePage) starting on a huge-page boundary.
void* map_aligned(std::size_t size) {
  void* raw =
      mmap(nullptr, size + kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) throw std::bad_alloc();
  const auto start = reinterpret_cast<std::uintptr_t>(raw);
  const std::uintptr_t aligned = round_up(start, kHugePage);
  if (aligned > start) munmap(raw, aligned - start);
  const std::size_t tail = start + size + kHugePage - (aligned + size);
  if (tail > 0) munmap(reinterpret_cast<void*>(aligned + size), tail);
  void* block = reinterpret_cast<void*>(aligned);
  madvise(block, size, MADV_HUGEPAGE);  // a kernel without THP refuses: 4 KiB pages as before
  return block;
}

class PooledAllocator : public cv::MatAllocator {
 public:
  cv::UMatData* allocate(int dims, const int* sizes, int type, void* given, std::size_t* step,
                         cv::AccessFlag, cv::UMatUsageFlags) const override {
    // The steps as cv::Mat's own allocator lays them out: rows packed, no padding.
    std::size_t total = CV_ELEM_SIZE(type);
    for (int i = dims - 1; i >= 0; --i) {
      if (step) {
        if (given && step[i] != cv::Mat::AUTO_STEP) {
          CV_Assert(total <= step[i]);
          total = step[i];
        } else {
          step[i] = total;
        }
      }
      total *= std::size_t(sizes[i]);
    }
    auto* u = new cv::UMatData(this);
    u->data = u->origdata = given ? static_cast<uchar*>(given) : take(total);
    u->size = total;
    if (given) u->flags |= cv::UMatData::USER_ALLOCATED;
    return u;
  }

  bool allocate(cv::UMatData* u, cv::AccessFlag, cv::UMatUsageFlags) const override {
    return u != nullptr;
  }

  void deallocate(cv::UMatData* u) const override {
    if (u == nullptr) return;
    CV_Assert(u->urefcount == 0 && u->refcount == 0);
    if (!(u->flags & cv::UMatData::USER_ALLOCATED)) give_back(u->origdata, u->size);
    delete u;
  }

 private:
  uchar* take(std::size_t bytes) const {
    if (bytes < kSmallest) return static_cast<uchar*>(cv::fastMalloc(bytes));
    const std::size_t size = round_up(bytes, kHugePage);
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = idle_.lower_bound(size);
    if (it != idle_.end() && it->first <= size + size / 4) {  // at most a quarter unused
      void* block = it->second;
      idle_bytes_ -= it->first;
      idle_.erase(it);
      return static_cast<uchar*>(block);
    }
    void* block = map_aligned(size);
    sizes_[block] = size;
    return static_cast<uchar*>(block);
  }

  void give_back(uchar* block, std::size_t bytes) const {
    if (bytes < kSmallest) return cv::fastFree(block);
    std::lock_guard<std::mutex> lock(mutex_);
    const auto mapped = sizes_.find(block);  // its own size: take() may give a larger block
    CV_Assert(mapped != sizes_.end());
    if (idle_bytes_ + mapped->second > kIdleLimit) {
      munmap(block, mapped->second);
      sizes_.erase(mapped);
      return;
    }
    idle_.emplace(mapped->second, block);
    idle_bytes_ += mapped->second;
  }

  mutable std::mutex mutex_;
  mutable std::multimap<std::size_t, void*> idle_;  // size -> block, for best fit
  mutable std::map<void*, std::size_t> sizes_;      // every large block, in use or idle
  mutable std::size_t idle_bytes_ = 0;
};

}  // namespace

void use_pooled_image_buffers() {
  // Never destroyed: Mats in static objects may outlive any other owner.
  static PooledAllocator* const allocator = new PooledAllocator;
  cv::Mat::setDefaultAllocator(allocator);
}

}  // namespace mien
