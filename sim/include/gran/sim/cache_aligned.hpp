#pragma once
// A std::vector whose storage starts on a 64-byte cache-line boundary (std::allocator only
// guarantees 16 bytes for double). The event calendar needs it: each of its nodes' 8 children
// is meant to be one cache line, and a group that straddles two lines costs two loads in every
// descent and update.

#include <cstddef>
#include <limits>
#include <new>
#include <vector>

namespace gran::sim {

template <class T>
class CacheAlignedAllocator {
 public:
  using value_type = T;
  static constexpr std::size_t line = alignof(T) > 64 ? alignof(T) : 64;

  CacheAlignedAllocator() = default;
  template <class U>
  explicit CacheAlignedAllocator(const CacheAlignedAllocator<U>& /*other*/) noexcept {}

  [[nodiscard]] T* allocate(std::size_t n) {
    if (n > std::numeric_limits<std::size_t>::max() / sizeof(T)) {
      throw std::bad_array_new_length();
    }
    return static_cast<T*>(::operator new (n * sizeof(T), std::align_val_t{line}));
  }
  void deallocate(T* p, std::size_t /*n*/) noexcept {
    ::operator delete (p, std::align_val_t{line});
  }

  friend bool operator==(const CacheAlignedAllocator& /*a*/, const CacheAlignedAllocator& /*b*/) {
    return true;
  }
};

template <class T>
using CacheAlignedVector = std::vector<T, CacheAlignedAllocator<T>>;

}  // namespace gran::sim
