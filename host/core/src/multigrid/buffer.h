// The allocator of the multigrid's large work arrays (private to hfgrid::core).
#pragma once

#include <cstdlib>
#include <new>
#include <utility>
#include <vector>

#include "../huge_pages.h"

namespace hfgrid::multigrid {

/// Allocator of the large work arrays: no zero-fill on resize (every array is written before it
/// is read), and transparent huge pages for arrays of 4 MiB or more, since first-touch page
/// faults cost as much as a few multigrid cycles on virtual machines.
template <class T>
struct BufferAllocator {
  using value_type = T;
  BufferAllocator() = default;
  template <class U>
  BufferAllocator(const BufferAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    constexpr std::size_t kHuge = std::size_t{2} << 20;
    void* p = nullptr;
    if (bytes >= 2 * kHuge) {
      if (posix_memalign(&p, kHuge, (bytes + kHuge - 1) / kHuge * kHuge) != 0) throw std::bad_alloc();
      detail::advise_huge_pages(p, (bytes + kHuge - 1) / kHuge * kHuge);
    } else {
      p = std::malloc(bytes > 0 ? bytes : 1);
      if (p == nullptr) throw std::bad_alloc();
    }
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t) noexcept { std::free(p); }
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;  // default-initialise: no zero-fill
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
  template <class U>
  bool operator==(const BufferAllocator<U>&) const noexcept {
    return true;
  }
};
template <class T>
using Buffer = std::vector<T, BufferAllocator<T>>;

}  // namespace hfgrid::multigrid
