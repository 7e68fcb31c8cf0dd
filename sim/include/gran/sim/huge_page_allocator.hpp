#pragma once
// The allocator of the engine's large arrays (particle records, cell slots, calendar): blocks
// of 1 MB or more are 2 MB aligned and marked for transparent huge pages (Linux madvise
// MADV_HUGEPAGE; Debian's default THP mode is "madvise", so without the advice every array
// lives on 4 kB pages). At N = 112768 the event loop reads about 11 MB at random, far more than
// the TLB covers in 4 kB pages, and on a virtual machine every TLB miss is a two-level page
// walk. The advice is only advice: where the kernel has no huge pages, nothing changes.
// Such blocks are rounded up to whole 2 MB pages (at most 1 MB extra per array).

#include <cstddef>
#include <cstdlib>
#include <limits>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace gran::sim {

template <class T>
class HugePageAllocator {
 public:
  using value_type = T;
  static constexpr std::size_t huge_page = std::size_t{2} << 20;

  HugePageAllocator() = default;
  template <class U>
  explicit HugePageAllocator(const HugePageAllocator<U>& /*other*/) noexcept {}

  [[nodiscard]] T* allocate(std::size_t n) {
    if (n > std::numeric_limits<std::size_t>::max() / sizeof(T) - huge_page) {
      throw std::bad_array_new_length();
    }
    const std::size_t bytes = n * sizeof(T);
    const std::size_t alignment = bytes >= huge_page / 2 ? huge_page : small_alignment;
    const std::size_t rounded = (bytes + alignment - 1) / alignment * alignment;
    void* p = std::aligned_alloc(alignment, rounded == 0 ? alignment : rounded);
    if (p == nullptr) throw std::bad_alloc();
#if defined(MADV_HUGEPAGE)
    if (alignment == huge_page) ::madvise(p, rounded, MADV_HUGEPAGE);
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t /*n*/) noexcept {
    std::free(p);
  }

  friend bool operator==(const HugePageAllocator& /*a*/, const HugePageAllocator& /*b*/) {
    return true;
  }

 private:
  static constexpr std::size_t small_alignment = alignof(T) > 64 ? alignof(T) : 64;
};

/// A std::vector on HugePageAllocator.
template <class T>
using HugePageVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace gran::sim
