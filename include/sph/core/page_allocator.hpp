#pragma once
// An allocator for the large work arrays that live for one phase of a step only (the octree's
// sort keys, the force loop's per-particle factors, the switch's previous div v): a block of at
// least 64 KiB is mapped from the operating system and unmapped when it is freed, so its memory
// leaves the process at once. From the C library's heap it would not: glibc raises its mmap
// threshold after the first large free, later blocks come from the heap, and a freed block the
// next phase's arrays do not fit into stays resident, so the resident set grows step by step
// (measured: 64 bytes a particle more than the engine holds, bench_step at 10^6 particles).
// Smaller blocks, and systems without mmap, use std::allocator.
#include <cstddef>
#include <memory>
#include <new>
#include <vector>

#if defined(__unix__) || defined(__APPLE__)
#include <sys/mman.h>
#define SPH_HAVE_MMAP 1
#endif

namespace sph {

template <class T>
struct PageAllocator {
  using value_type = T;
  static constexpr std::size_t mapped_bytes = std::size_t(1) << 16;  ///< blocks from this size are mapped

  PageAllocator() = default;
  template <class U>
  PageAllocator(const PageAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
#ifdef SPH_HAVE_MMAP
    const std::size_t bytes = n * sizeof(T);
    if (bytes >= mapped_bytes) {
      void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
      if (p == MAP_FAILED) throw std::bad_alloc();
      return static_cast<T*>(p);
    }
#endif
    return std::allocator<T>().allocate(n);
  }
  void deallocate(T* p, std::size_t n) noexcept {
#ifdef SPH_HAVE_MMAP
    const std::size_t bytes = n * sizeof(T);
    if (bytes >= mapped_bytes) {
      munmap(p, bytes);
      return;
    }
#endif
    std::allocator<T>().deallocate(p, n);
  }
  template <class U>
  bool operator==(const PageAllocator<U>&) const noexcept {
    return true;
  }
};

/// A vector for a work array of one phase; release() gives its memory back.
template <class T>
using WorkVector = std::vector<T, PageAllocator<T>>;

template <class T>
void release(WorkVector<T>& v) {
  WorkVector<T>().swap(v);
}

}  // namespace sph
