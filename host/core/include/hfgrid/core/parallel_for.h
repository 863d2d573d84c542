// The OpenMP loop helpers for the grid kernels of the core (multigrid, assembly) and the emulator.
#pragma once

#ifdef _OPENMP
#include <omp.h>
#endif

#include <algorithm>
#include <thread>

#include "hfgrid/core/grid.h"

namespace hfgrid {

/// Passes over fewer cells than this (the multigrid kernels on a level, the assembly of a grid's
/// Laplace system) run on one thread: a team's start and its barriers cost more than they save.
inline constexpr Index kParallelCells = 65536;

/// omp_get_max_threads(), or 1 in a build without OpenMP (HFGRID_OPENMP=OFF: the loops run serially).
inline int max_threads() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

/// omp_get_num_procs(), or the hardware's thread count in a build without OpenMP.
inline int num_procs() {
#ifdef _OPENMP
  return omp_get_num_procs();
#else
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
#endif
}

/// Sets the calling thread's OpenMP team size for a scope and restores it after. nthreads-var is
/// an ICV of the thread's data environment (OpenMP 5.2 §2.4), so omp_set_num_threads in one
/// thread leaves the others' teams alone: worker threads that each solve on one core set 1, so
/// that the parallel kernels they call do not start a team per worker beyond the cores.
class ThreadLimit {
 public:
  explicit ThreadLimit(int threads) {
#ifdef _OPENMP
    before_ = omp_get_max_threads();
    omp_set_num_threads(std::max(1, threads));
#else
    (void)threads;
#endif
  }
  ~ThreadLimit() {
#ifdef _OPENMP
    omp_set_num_threads(before_);
#endif
  }
  ThreadLimit(const ThreadLimit&) = delete;
  ThreadLimit& operator=(const ThreadLimit&) = delete;

 private:
  [[maybe_unused]] int before_ = 1;
};

namespace detail {
/// The largest team spread_team has placed for the calling thread (libgomp keeps a thread's team
/// between its parallel regions; a larger one adds threads).
inline thread_local int spread_threads = 1;
void place_team(int threads);
}  // namespace detail

/// Places the OpenMP team of `threads` threads of the calling thread, once, each worker on a CPU
/// other than the caller's, before its first parallel region runs. Linux queues a new thread on
/// the CPU of the thread that creates it, and on a machine whose CPUs share no cache that the
/// kernel knows of (the 2-CPU build VM: no cache topology in sysfs) it looks for an idle CPU
/// neither when the thread starts nor when it is woken, so the new worker shares its master's CPU
/// until the periodic load balancing moves it, some milliseconds later: the first three parallel
/// regions of `hfgrid solve` at 1024^2, the assembly, ran one thread at a time, 6.9 ms against
/// 3.9 ms placed (docs/performance.md, "Twelfth pass"). Each worker moves itself (affinity set to
/// one CPU, then back to its whole mask: a move, not a binding) while the master yields to it.
/// Nothing is done where the user binds the threads (OMP_PROC_BIND) or allows one CPU only.
inline void spread_team(int threads) {
  if (threads > detail::spread_threads) detail::place_team(threads);
}

/// f(k) for k in [0, count): an OpenMP loop when `parallel` and threads > 1, a plain loop
/// otherwise (a parallel region with an if(false) clause still costs a libgomp call).
template <class F>
void for_range(Index count, int threads, bool parallel, F&& f) {
  if (parallel && threads > 1) {
    spread_team(threads);
#pragma omp parallel for schedule(static) num_threads(threads)
    for (Index k = 0; k < count; ++k) f(k);
  } else {
    for (Index k = 0; k < count; ++k) f(k);
  }
}

/// Cells per block of for_blocks (and of the multigrid's sum_blocks): enough that a block's loop
/// outweighs its call, few enough that the blocks share out evenly between the threads.
inline constexpr Index kBlockCells = 4096;

/// f(k0, k1) for the blocks [k0, k1) of kBlockCells cells that cover [0, count), run as for_range
/// runs its loop. A vectorisable block loop belongs in a function that takes its vectors as
/// arguments: GCC 12 leaves a loop that reads them through a lambda's captures scalar in the copy
/// OpenMP outlines for the parallel region (docs/performance.md, "Tenth pass").
template <class F>
void for_blocks(Index count, int threads, bool parallel, F&& f) {
  for_range((count + kBlockCells - 1) / kBlockCells, threads, parallel,
            [&](Index blk) { f(blk * kBlockCells, std::min(count, (blk + 1) * kBlockCells)); });
}

/// The bitwise OR of f(k) over k in [0, count), f returning flags (bits of an unsigned), run as
/// for_range runs its loop: an OpenMP reduction when `parallel` and threads > 1.
template <class F>
unsigned or_range(Index count, int threads, bool parallel, F&& f) {
  unsigned acc = 0;
  if (parallel && threads > 1) {
    spread_team(threads);
#pragma omp parallel for schedule(static) num_threads(threads) reduction(| : acc)
    for (Index k = 0; k < count; ++k) acc |= f(k);
  } else {
    for (Index k = 0; k < count; ++k) acc |= f(k);
  }
  return acc;
}

}  // namespace hfgrid
