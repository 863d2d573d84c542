// The CLI's memory on transparent huge pages (madvise(2) MADV_HUGEPAGE; the kernel's "madvise"
// THP mode, the Debian default). A 1024^2 solve touches about 120 MB of fresh memory (the grid,
// its copies, the system's index maps, the multigrid's levels, the field). With 4 KiB pages that
// is some 30 000 first-touch page faults, at about 8.5 us each on this virtual machine against
// 0.2 us per 4 KiB of a huge page (docs/performance.md, "Whole process").
//
// malloc is replaced by a function of this executable (the symbol interposes for every library
// the process loads; glibc manual, "Replacing malloc"). It does not replace the allocator: every
// block still comes from glibc's own malloc or memalign (__libc_malloc, __libc_memalign, exported
// by glibc for this use), so glibc's free, realloc, calloc and malloc_usable_size, which are not
// replaced, apply to it unchanged. calloc stays glibc's: it leaves a fresh block to the kernel's
// zero pages, so a block that is never written costs no memory (the temporaries of Eigen's sparse
// products come through calloc, as GCC turns a malloc followed by a zero fill into one).
//
// The heap's first kReserve bytes are reserved before main and marked before anything touches
// them: the break is moved to 16 bytes below a 2 MiB boundary (glibc accepts a break moved by
// someone else and starts its next region there; malloc.c, sysmalloc, "foreign sbrk"), and one
// block of kReserve bytes is taken from glibc and given back at once. glibc grows its heap by that
// block in one step; the block's chunk header lies below the boundary, in the heap's head, which
// is touched anyway, and the header glibc writes after it lies just past the reserve. The
// reserve's whole 2 MiB pages are marked, and the freed block stays in the heap as its top chunk
// (nothing is trimmed, below), from which glibc then carves every block, small or large, packed
// as it would anyway. Address space costs nothing until it is touched: the reserve only fixes
// where the heap lies. A touched 2 MiB range of it is one huge page instead of 512 first-touch
// faults.
//
// This replaced marking as the heap grew (the heap's first 64 MiB, after each block) with large
// blocks aligned to 2 MiB: glibc writes a chunk header into new heap space before a malloc
// returns, which left that space's first 2 MiB page on 4 KiB pages, and the gaps that the
// alignment left in the heap, which small blocks then used, were 4 KiB pages beyond the first
// 64 MiB. `hfgrid solve` at 1024^2 took 1 370 page faults, 1 000 of them on 4 KiB pages of the
// heap; now 293, and 124 MiB of peak memory against 150 MiB (docs/performance.md, "Twelfth
// pass").
//
// A process that outgrows the reserve (about 1 GiB; a 2048^2 multigrid solve peaks at 466 MiB)
// gets the old treatment beyond it: a block of 1 MiB or more that does not fit in the reserve is
// aligned to 2 MiB and marked on its own, and smaller blocks there stay on 4 KiB pages. Where the
// break cannot be moved (a limit on the data segment), glibc takes the reserve from mmap instead,
// which works the same.
//
// Large blocks also stay in the process once freed: glibc's mmap threshold is raised to 1 GiB and
// its trim threshold to 2 GiB (mallopt(3) takes an int), so a freed block goes back to malloc's
// free lists, for the next allocation to reuse, instead of back to the kernel. Each munmap of a
// block that another thread has touched costs a TLB shootdown between the cores, and the end of a
// 1024^2 multigrid solve, which frees its system and hierarchy, took 3 ms that way
// (docs/performance.md, "Whole process"). A CLI process is short, and its memory is returned when
// it exits.
//
// Every thread allocates from glibc's main arena (M_ARENA_MAX 1). A thread's own arena grows in
// heaps of at most 64 MiB and would lie outside the reserve; since nothing is trimmed, the two
// workers of a scenario set, which allocate the fields' 1-2 MiB blocks and free them on the other
// thread, grew Berlin_1_256's full set (`hfgrid plan --scen`, mixed, three weights) to a peak of
// 650 MiB against 280 MiB in the main arena alone (docs/performance.md, "Eighth pass"). The
// program allocates a few blocks per field, not per cell, so the one arena's lock is not
// contended.
//
// Sanitizer builds keep the runtime's own allocation functions (their checks live there).
#include <malloc.h>
#include <sys/mman.h>

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <limits>
#include <new>

#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)

extern "C" {
void* __libc_malloc(std::size_t bytes);                           // NOLINT: glibc's own malloc
void* __libc_memalign(std::size_t alignment, std::size_t bytes);  // NOLINT: glibc's own memalign
}

namespace {

constexpr std::size_t kHugePage = std::size_t{2} << 20;  // x86-64 PMD page, bytes
constexpr int kTopPad = 64 << 20;                        // bytes the heap grows by beyond a request
// The marked heap, bytes: below the mmap threshold (1 GiB, set below), so glibc takes it from the
// heap.
constexpr std::size_t kReserve = std::size_t{1022} << 20;
// Beyond the reserve, blocks of this many bytes and more are aligned and marked on their own.
constexpr std::size_t kLarge = std::size_t{1} << 20;

/// The marked reserve [reserve_begin, reserve_end) (both 0 when it could not be taken).
std::uintptr_t reserve_begin = 0, reserve_end = 0;

/// Marks the whole 2 MiB pages inside [p, p + bytes) (a hint: without it the memory still works).
void advise(std::uintptr_t p, std::size_t bytes) noexcept {
  const std::uintptr_t lo = (p + kHugePage - 1) & ~(kHugePage - 1);
  const std::uintptr_t hi = (p + bytes) & ~(kHugePage - 1);
  if (hi > lo) madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
}

/// A block of `bytes` from glibc's allocator, on huge pages when it lies in the reserve or is
/// large; nullptr when the memory is not there (errno ENOMEM, as glibc sets it).
void* allocate_block(std::size_t bytes) noexcept {
  void* p = __libc_malloc(bytes);
  const auto a = reinterpret_cast<std::uintptr_t>(p);
  if (p == nullptr || bytes < kLarge || (a >= reserve_begin && a + bytes <= reserve_end)) return p;
  // a large block beyond the reserve (or a mapped one, of 1 GiB or more): on huge pages of its own
  std::free(p);
  if (bytes > ~std::size_t{0} - kHugePage) return nullptr;  // rounding would overflow
  const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
  p = __libc_memalign(kHugePage, rounded);
  if (p != nullptr) advise(reinterpret_cast<std::uintptr_t>(p), rounded);
  return p;
}

void* allocate(std::size_t bytes) {
  void* p = allocate_block(bytes > 0 ? bytes : 1);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

/// Sets glibc's thresholds and takes the marked reserve, once, before main.
const struct HeapReserve {
  HeapReserve() {
    mallopt(M_MMAP_THRESHOLD, 1 << 30);  // bytes; larger blocks are still mapped on their own
    mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max());
    mallopt(M_TOP_PAD, kTopPad);
    mallopt(M_ARENA_MAX, 1);
    const auto brk = reinterpret_cast<std::uintptr_t>(sbrk(0));
    // the first chunk's header (16 bytes on x86-64) just below a 2 MiB boundary
    const std::uintptr_t header = ((brk + 16 + kHugePage - 1) & ~(kHugePage - 1)) - 16;
    if (brk != static_cast<std::uintptr_t>(-1) && header > brk)
      (void)sbrk(static_cast<std::intptr_t>(header - brk));
    void* p = __libc_malloc(kReserve);
    if (p == nullptr) return;  // no reserve: every block is treated as beyond it
    reserve_begin = reinterpret_cast<std::uintptr_t>(p);
    reserve_end = reserve_begin + kReserve;
    advise(reserve_begin, kReserve);
    std::free(p);
  }
} heap_reserve;

}  // namespace

extern "C" void* malloc(std::size_t bytes) { return allocate_block(bytes); }

void* operator new(std::size_t bytes) { return allocate(bytes); }
void* operator new[](std::size_t bytes) { return allocate(bytes); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

#endif
