// The CLI's global allocation functions: blocks of 4 MiB or more are aligned to 2 MiB and marked
// for transparent huge pages (madvise(2), MADV_HUGEPAGE; the kernel's "madvise" THP mode, the
// Debian default). A 1024^2 solve touches about 120 MB of fresh std::vector memory (the grid,
// its copies, the system's index maps, the field); with 4 KiB pages that is some 18 000
// first-touch page faults, which on a virtual machine cost a third of the whole process
// (docs/performance.md, "Whole process"). The multigrid's own work arrays do the same through
// their allocator (host/core/src/multigrid/buffer.h). Every block is released with free(), as
// the default functions of libstdc++ do, so memory from either side may be freed by the other.
//
// Sanitizer builds keep the runtime's own allocation functions (their checks live there).
#include <sys/mman.h>

#include <cstdlib>
#include <new>

#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)

namespace {

constexpr std::size_t kHugePage = std::size_t{2} << 20;  // x86-64 PMD page, bytes
constexpr std::size_t kLarge = 2 * kHugePage;            // smaller blocks: plain malloc

void* allocate(std::size_t bytes) {
  if (bytes >= kLarge) {
    const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
    void* p = nullptr;
    if (posix_memalign(&p, kHugePage, rounded) != 0) throw std::bad_alloc();
    madvise(p, rounded, MADV_HUGEPAGE);  // a hint: without it the block still works
    return p;
  }
  void* p = std::malloc(bytes > 0 ? bytes : 1);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

}  // namespace

void* operator new(std::size_t bytes) { return allocate(bytes); }
void* operator new[](std::size_t bytes) { return allocate(bytes); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

#endif
