#pragma once
/// An allocator for large pixel buffers: allocations of 4 MiB and more are 2 MiB-aligned and
/// marked MADV_HUGEPAGE, so a 64 MiB image faults in 32 huge pages instead of 16384 small ones
/// (on a virtual machine each fault is costly: page faults were a fifth of a 2048^2 warp).
/// Smaller allocations, and systems without transparent huge pages, get plain memory.

#include <cstddef>
#include <cstdlib>
#include <new>
#include <utility>

#include <sys/mman.h>

namespace splat {

template <class T>
struct HugePageAllocator {
  using value_type = T;
  static constexpr size_t kHuge = size_t(2) << 20;

  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) {}

  T* allocate(size_t n) {
    const size_t bytes = n * sizeof(T);
    if (bytes < 2 * kHuge) {
      void* p = ::operator new(bytes, std::align_val_t(alignof(T) < 16 ? 16 : alignof(T)));
      return static_cast<T*>(p);
    }
    const size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
    void* p = std::aligned_alloc(kHuge, rounded);
    if (!p) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
    ::madvise(p, rounded, MADV_HUGEPAGE);
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, size_t n) {
    if (n * sizeof(T) < 2 * kHuge)
      ::operator delete(p, std::align_val_t(alignof(T) < 16 ? 16 : alignof(T)));
    else
      std::free(p);
  }
  /// Default-initialization: trivial types (pixels, bytes) are left unset, not zeroed. Copies
  /// and fills go through the second overload.
  template <class U>
  void construct(U* p) {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const {
    return true;
  }
};

}  // namespace splat
