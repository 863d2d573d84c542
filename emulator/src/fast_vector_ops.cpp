#include "fast_vector_ops.h"

#include <nvector/nvector_openmp.h>
#include <nvector/nvector_serial.h>

#include <cmath>

namespace hfgrid::emulator::detail {

namespace {

int threads_of(N_Vector v) { return N_VGetVectorID(v) == SUNDIALS_NVEC_OPENMP ? NV_NUM_THREADS_OMP(v) : 1; }

sunrealtype dot(N_Vector x, N_Vector y) {
  const sunindextype n = N_VGetLength(x);
  const double* a = N_VGetArrayPointer(x);
  const double* b = N_VGetArrayPointer(y);
  const int t = threads_of(x);
  double s = 0.0;
  if (t > 1) {
#pragma omp parallel for simd reduction(+ : s) schedule(static) num_threads(t)
    for (sunindextype i = 0; i < n; ++i) s += a[i] * b[i];
  } else {
#pragma omp simd reduction(+ : s)
    for (sunindextype i = 0; i < n; ++i) s += a[i] * b[i];
  }
  return s;
}

sunrealtype wsqrsum(N_Vector x, N_Vector w) {
  const sunindextype n = N_VGetLength(x);
  const double* a = N_VGetArrayPointer(x);
  const double* b = N_VGetArrayPointer(w);
  const int t = threads_of(x);
  double s = 0.0;
  if (t > 1) {
#pragma omp parallel for simd reduction(+ : s) schedule(static) num_threads(t)
    for (sunindextype i = 0; i < n; ++i) {
      const double p = a[i] * b[i];
      s += p * p;
    }
  } else {
#pragma omp simd reduction(+ : s)
    for (sunindextype i = 0; i < n; ++i) {
      const double p = a[i] * b[i];
      s += p * p;
    }
  }
  return s;
}

// The weighted root-mean-square norm of SUNDIALS: sqrt(sum (x_i w_i)^2 / N).
sunrealtype wrms(N_Vector x, N_Vector w) {
  return std::sqrt(wsqrsum(x, w) / static_cast<double>(N_VGetLength(x)));
}

sunrealtype maxnorm(N_Vector x) {
  const sunindextype n = N_VGetLength(x);
  const double* a = N_VGetArrayPointer(x);
  const int t = threads_of(x);
  double m = 0.0;
  if (t > 1) {
#pragma omp parallel for simd reduction(max : m) schedule(static) num_threads(t)
    for (sunindextype i = 0; i < n; ++i) {
      const double v = std::fabs(a[i]);
      m = v > m ? v : m;  // (std::fmax is a libm call here, not vectorised)
    }
  } else {
#pragma omp simd reduction(max : m)
    for (sunindextype i = 0; i < n; ++i) {
      const double v = std::fabs(a[i]);
      m = v > m ? v : m;  // (std::fmax is a libm call here, not vectorised)
    }
  }
  return m;
}

}  // namespace

void install_fast_reductions(N_Vector v) {
  // SUNDIALS' fused operations (one pass for CVODE's linear combinations of the Nordsieck
  // history instead of a chain of N_VLinearSum passes) are off by default for these vectors.
  if (N_VGetVectorID(v) == SUNDIALS_NVEC_OPENMP)
    N_VEnableFusedOps_OpenMP(v, SUNTRUE);
  else
    N_VEnableFusedOps_Serial(v, SUNTRUE);
  v->ops->nvdotprod = dot;
  v->ops->nvdotprodlocal = dot;
  v->ops->nvwrmsnorm = wrms;
  v->ops->nvwsqrsumlocal = wsqrsum;
  v->ops->nvmaxnorm = maxnorm;
  v->ops->nvmaxnormlocal = maxnorm;
}

double max_abs_diff(const double* x, const double* y, long n, int threads) {
  double m = 0.0;
  if (threads > 1) {
#pragma omp parallel for simd reduction(max : m) schedule(static) num_threads(threads)
    for (long i = 0; i < n; ++i) {
      const double v = std::fabs(x[i] - y[i]);
      m = v > m ? v : m;
    }
  } else {
#pragma omp simd reduction(max : m)
    for (long i = 0; i < n; ++i) {
      const double v = std::fabs(x[i] - y[i]);
      m = v > m ? v : m;
    }
  }
  return m;
}

}  // namespace hfgrid::emulator::detail
