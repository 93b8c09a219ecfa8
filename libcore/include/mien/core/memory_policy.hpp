// The memory policy of the tools and benchmarks: keep freed memory in the process instead of
// returning it to the kernel. Image buffers are large and short-lived, and on this class of VM a
// page fault costs more than the image work (docs/design-notes.md, "Memory policy of the tools").
// Thread-safety: call once at start-up, before any thread is made.
#pragma once

#ifdef __GLIBC__
#include <malloc.h>
#endif

namespace mien {

inline void keep_freed_memory() {
#ifdef __GLIBC__
  mallopt(M_MMAP_THRESHOLD, 512 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024);
#endif
}

// cv::Mat buffers of 1 MiB and more from 2 MiB pages (transparent huge pages, madvise), kept
// for reuse after release (up to 1 GiB idle): a fresh megapixel image then costs one page fault
// instead of a thousand. Smaller buffers are cv::fastMalloc's. Sets cv::Mat's default allocator.
void use_pooled_image_buffers();

}  // namespace mien
