// One OpenMP loop helper for the grid kernels of the core's multigrid and the emulator.
#pragma once

#ifdef _OPENMP
#include <omp.h>
#endif

#include <algorithm>
#include <thread>

#include "hfgrid/core/grid.h"

namespace hfgrid {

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

/// f(k) for k in [0, count): an OpenMP loop when `parallel` and threads > 1, a plain loop
/// otherwise (a parallel region with an if(false) clause still costs a libgomp call).
template <class F>
void for_range(Index count, int threads, bool parallel, F&& f) {
  if (parallel && threads > 1) {
#pragma omp parallel for schedule(static) num_threads(threads)
    for (Index k = 0; k < count; ++k) f(k);
  } else {
    for (Index k = 0; k < count; ++k) f(k);
  }
}

}  // namespace hfgrid
