// Transparent huge pages for the core's large result arrays (private to hfgrid::core).
#pragma once

#include <sys/mman.h>

#include <cstddef>
#include <cstdint>

namespace hfgrid::detail {

/// Marks the whole 2 MiB pages inside [p, p + bytes) MADV_HUGEPAGE (madvise(2); the kernel's
/// "madvise" THP mode, the Debian default), to be called before the block's first touch. On the
/// build VM a first-touch fault costs about 9.5 us a 4 KiB page against 0.2 us per 4 KiB of a
/// huge page (docs/performance.md, "Whole process"); the index maps of a 2048^2 system alone are
/// 16 000 pages. A hint: where it fails, or THP is off, only the speed differs. The
/// multigrid's work arrays do the same through their allocator (multigrid/buffer.h).
inline void advise_huge_pages(const void* p, std::size_t bytes) {
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  const auto first = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t lo = (first + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t hi = (first + bytes) & ~(kHuge - 1);
  if (hi > lo) madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
}

}  // namespace hfgrid::detail
