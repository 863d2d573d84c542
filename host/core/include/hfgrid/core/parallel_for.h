// One OpenMP loop helper for the grid kernels of the core's multigrid and the emulator.
#pragma once

#include "hfgrid/core/grid.h"

namespace hfgrid {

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
