// Vectorised (and, for OpenMP vectors, threaded) reductions installed in an N_Vector's ops table.
//
// SUNDIALS' serial dot product and weighted RMS norm accumulate into one scalar in order, a
// chain of dependent additions (4 cycles each): about 125 us for a 256^2 vector, a third of a
// Krylov-path step. These replacements let the compiler split the sum over SIMD lanes
// (`omp simd reduction`, a reassociation only: the result differs from the sequential sum by
// round-off). Clones inherit the ops table, so installing them on CVODE's template vector
// covers every vector CVODE and its linear solver create.
#pragma once

#include <sundials/sundials_nvector.h>

namespace hfgrid::emulator::detail {

/// Enables SUNDIALS' fused vector operations and replaces nvdotprod, nvwrmsnorm, nvwsqrsumlocal,
/// nvdotprodlocal and nvmaxnorm of a serial or OpenMP vector (an OpenMP vector keeps its threads).
void install_fast_reductions(N_Vector v);

/// max over i of |x_i - y_i| (simd, `threads` OpenMP threads).
double max_abs_diff(const double* x, const double* y, long n, int threads);

}  // namespace hfgrid::emulator::detail
