// The CLI's large allocations on transparent huge pages: blocks of 1 MiB or more, whether they
// come from operator new (std::vector) or from malloc (Eigen's vectors, CHOLMOD, libpng), are
// aligned to 2 MiB and marked MADV_HUGEPAGE (madvise(2); the kernel's "madvise" THP mode, the
// Debian default). A 1024^2 solve touches about 120 MB of fresh memory (the grid, its copies,
// the system's index maps, the multigrid's levels, the field). With 4 KiB pages that is some
// 9 000 first-touch page faults, at about 9.5 us each on this virtual machine against 0.2 us per
// 4 KiB of a huge page (docs/performance.md, "Whole process"); the multigrid's own work arrays do
// the same through their allocator (host/core/src/multigrid/buffer.h).
//
// malloc is replaced by a function of this executable (the symbol interposes for every library
// the process loads; glibc manual, "Replacing malloc"). It does not replace the allocator: every
// block still comes from glibc's own malloc or memalign (__libc_malloc, __libc_memalign, exported
// by glibc for this use), so glibc's free, realloc, calloc and malloc_usable_size, which are not
// replaced, apply to it unchanged. This is what glibc's tunable glibc.malloc.hugetlb=1 does for
// mmap'd chunks, which a process cannot set for itself once started. A block's size is rounded up
// to whole huge pages; for the rare blocks of 1-2 MiB that at most doubles their memory. calloc
// stays glibc's: it leaves a fresh block to the kernel's zero pages, so a block that is never
// written costs no memory (zeroing every large calloc block here grew the peak memory of
// `hfgrid solve --method rbsor` at 1024^2 from 128 to 217 MiB: the temporaries of Eigen's sparse
// products come through calloc, as GCC turns a malloc followed by a zero fill into one).
//
// Large blocks also stay in the process once freed: glibc's mmap threshold is raised to 1 GiB and
// its trim threshold to 2 GiB (mallopt(3) takes an int), so a freed block goes back to malloc's
// free lists, for the next allocation to reuse, instead of back to the kernel. Each munmap of a
// block that another thread has touched costs a TLB shootdown between the cores, and the end of a
// 1024^2 multigrid solve, which frees its system and hierarchy, took 3 ms that way
// (docs/performance.md, "Whole process"). A CLI process is short, and its memory is returned when
// it exits.
//
// The smaller blocks get huge pages too, in the heap's first 64 MiB: glibc grows the main arena's
// heap by 64 MiB beyond a request (M_TOP_PAD), and after each block this file's malloc marks the
// whole 2 MiB pages that the heap has grown by since the last block MADV_HUGEPAGE, before anything
// but glibc's chunk headers has touched them (glibc keeps the break in a variable, so sbrk(0) is
// no system call). Address space costs nothing until it is touched, and a touched 2 MiB range is
// then one huge page instead of 512 first-touch faults. Blocks below 1 MiB are most of what the
// field of a 256^2 map allocates (its unknowns' maps, the layers' windows, the multigrid's levels):
// a cold `hfgrid plan --bc mixed` on Berlin_1_256 took some 6 800 page faults, about 55 ms, before,
// and `hfgrid solve` at 256^2 took 28-30 ms against 16 ms now (docs/performance.md, "Eleventh
// pass"). Beyond the first 64 MiB the heap stays on 4 KiB pages: there a process allocates mostly
// blocks of 1 MiB and more (huge pages above), and the pieces that their 2 MiB alignment leaves in
// the heap, which smaller blocks then use, would each commit a whole huge page (the peak memory of
// `hfgrid solve` at 1024^2: 132 MiB with 4 KiB pages, 184 MiB with the whole heap marked, 150 MiB
// with its first 64 MiB).
//
// Every thread allocates from glibc's main arena (M_ARENA_MAX 1). A thread's own arena grows in
// heaps of at most 64 MiB, and 2 MiB-aligned blocks carved from them leave pieces that the next
// aligned block cannot use; since nothing is trimmed, the two workers of a scenario set, which
// allocate the fields' 1-2 MiB blocks and free them on the other thread, grew Berlin_1_256's full
// set (`hfgrid plan --scen`, mixed, three weights) to a peak of 650 MiB against 280 MiB in the
// main arena alone (docs/performance.md, "Eighth pass"). The program allocates a few blocks per
// field, not per cell, so the one arena's lock is not contended.
//
// Sanitizer builds keep the runtime's own allocation functions (their checks live there).
#include <malloc.h>
#include <sys/mman.h>

#include <unistd.h>

#include <algorithm>
#include <atomic>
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

constexpr std::size_t kHugePage = std::size_t{2} << 20;         // x86-64 PMD page, bytes
constexpr std::size_t kLarge = std::size_t{1} << 20;            // smaller blocks: glibc's malloc as is
constexpr int kTopPad = 64 << 20;                               // bytes the heap grows by beyond a request
constexpr std::uintptr_t kHugeHeap = std::uintptr_t{64} << 20;  // heap growth marked, bytes

/// The end of the part of the main arena's heap that has been marked for huge pages.
std::atomic<std::uintptr_t> marked_end{0};
std::uintptr_t heap_start = 0;  ///< the break before main

/// Marks the whole 2 MiB pages of the heap that glibc has grown since the last call (sbrk(0) is
/// glibc's record of the break, not a system call). Two threads racing here mark parts of the
/// same range, which does no harm (madvise(2) of a marked range changes nothing).
void mark_heap_growth() noexcept {
  const auto end = reinterpret_cast<std::uintptr_t>(sbrk(0));
  std::uintptr_t seen = marked_end.load(std::memory_order_relaxed);
  if (seen == 0 || end <= seen || !marked_end.compare_exchange_strong(seen, end)) return;
  const std::uintptr_t lo = (seen + kHugePage - 1) & ~(kHugePage - 1);
  const std::uintptr_t hi = std::min(end, heap_start + kHugeHeap) & ~(kHugePage - 1);
  if (hi > lo) madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);  // a hint
}

/// A block of `bytes` from glibc's allocator, on huge pages when it is large; nullptr when the
/// memory is not there (errno ENOMEM, as glibc sets it).
void* allocate_block(std::size_t bytes) noexcept {
  if (bytes < kLarge) {
    void* p = __libc_malloc(bytes);
    mark_heap_growth();
    return p;
  }
  if (bytes > ~std::size_t{0} - kHugePage) return nullptr;  // rounding would overflow
  const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
  void* p = __libc_memalign(kHugePage, rounded);
  mark_heap_growth();
  if (p != nullptr) madvise(p, rounded, MADV_HUGEPAGE);  // a hint: without it the block still works
  return p;
}

void* allocate(std::size_t bytes) {
  void* p = allocate_block(bytes > 0 ? bytes : 1);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

/// Sets glibc's thresholds once, before main, and starts marking the heap's growth.
const struct KeepFreedBlocks {
  KeepFreedBlocks() {
    mallopt(M_MMAP_THRESHOLD, 1 << 30);  // bytes; larger blocks are still mapped on their own
    mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max());
    mallopt(M_TOP_PAD, kTopPad);
    mallopt(M_ARENA_MAX, 1);
    heap_start = reinterpret_cast<std::uintptr_t>(sbrk(0));
    marked_end.store(heap_start);  // the heap so far: touched
  }
} keep_freed_blocks;

}  // namespace

extern "C" void* malloc(std::size_t bytes) { return allocate_block(bytes); }

void* operator new(std::size_t bytes) { return allocate(bytes); }
void* operator new[](std::size_t bytes) { return allocate(bytes); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

#endif
