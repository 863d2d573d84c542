// OpenMP policy of the emulator's large-array kernels (the Krylov path's right-hand side,
// Jacobian-vector product, preconditioner and N_Vector operations).
#pragma once

#include <stdlib.h>

#include "hfgrid/core/grid.h"
#include "hfgrid/core/parallel_for.h"

namespace hfgrid::emulator::detail {

/// From this many state nodes on the emulator's kernels and vectors use OpenMP; below it one
/// thread (a parallel region costs a few microseconds, a 256^2 vector operation about 30).
inline constexpr Index kParallelNodes = Index{1} << 18;

/// Threads for an array of `nodes` state nodes: OpenMP's default from kParallelNodes on, but one
/// thread unless the machine has a free core (1-minute load average at most the processor count
/// minus one). Stricter than the core's multigrid (host/core/src/multigrid_solver.cpp,
/// default_threads: one thread above twice the processor count) because a settle run has
/// thousands of parallel regions, each ending in a barrier that waits for a time slice of every
/// thread: at 1024^2 and load 6-10 on 2 cores, two threads used more than 3x the CPU time of one.
inline int auto_threads(Index nodes) {
  const int threads = max_threads();
  if (threads <= 1 || nodes < kParallelNodes) return 1;
  double load[1] = {0.0};
  if (getloadavg(load, 1) == 1 && load[0] > num_procs() - 1.0) return 1;
  return threads;
}

using ::hfgrid::for_range;  // hfgrid/core/parallel_for.h

}  // namespace hfgrid::emulator::detail
