// One level of the core's multigrid hierarchy and the views of its stencil (private to
// hfgrid::core). The line structure and the kernels it shares with the emulator's W-cycle are in
// hfgrid/core/multigrid_parts.h.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "buffer.h"
#include "hfgrid/core/multigrid_parts.h"

namespace hfgrid::multigrid {

/// A level: its lines (multigrid_parts.h) and its stencil.
struct Level : LevelLines {
  // The stencil in single precision: (A x)_i = d_i x_i - sum over links w x_neighbour.
  Buffer<float> d, dinv;
  std::vector<Buffer<float>> w;  ///< w[a][i]: weight of the link from i to its +1 neighbour along a

  /// Unit-weight form of the same stencil (the fine level of an assembled grid Laplacian; d and
  /// dinv hold its diagonal, w is unused): bit a of mask[i] is the link i -> +1 along a and deg[i]
  /// the (integer) diagonal, read while the hierarchy is built; the kernels use UnitStencil.
  bool unit = false;
  Buffer<std::uint8_t> mask, deg;
  Buffer<float> on;  ///< unit level: 1 on the active cells, 0 on the others

  Buffer<float> x, b, v, rt, c2, wv;  // work vectors (not zero-filled)
  bool krylov = false;                ///< solved by the K-cycle (two Krylov steps) from the finer level
  Index active = 0;

  float link_at(int a, Index i) const { return unit ? float((mask[uz(i)] >> a) & 1u) : w[uz(a)][uz(i)]; }
  float diag_at(Index i) const { return unit ? float(deg[uz(i)]) : d[uz(i)]; }
};

/// The fine stencil in double precision (kept only when single precision would round it).
struct DoubleStencil {
  std::vector<double> d;
  std::vector<std::vector<double>> w;
};

// ---- stencil views (the convention: multigrid_parts.h) ----
// WeightStencil (single-precision weights: every coarse level, the fine level of a weighted
// system) is in multigrid_parts.h.

/// Unit weights, the assembled grid Laplacian, where every link joins two active cells and every
/// two neighbouring active cells are linked (Hierarchy::make_unit checks it): A x needs no link
/// weights when x is zero on the inactive cells. Every vector these kernels see keeps that: the
/// smoother sets an inactive cell to dinv * (...) = 0, and the residual, A x and the prolongation
/// are masked by keep(). d is the diagonal (0 on inactive cells), dinv its inverse (0 there),
/// `on` 1 on the active cells and 0 on the others (a product, not a branch, so loops vectorise).
struct UnitStencil {
  const float* d;
  const float* dinv;
  const float* on;
  float wrap0;  ///< the wrap link of an axis-0 line: 1 on a periodic axis 0, else 0
  static constexpr float link(int, Index) { return 1.0f; }
  float diag(Index i) const { return d[i]; }
  float inv(Index i) const { return dinv[i]; }
};

inline float wrap_link(const UnitStencil& st, Index) { return st.wrap0; }

/// v on an active cell of a unit level, 0 on an inactive one; v for every other stencil.
template <class St, class T>
inline T keep(const St&, Index, T v) {
  return v;
}
template <class T>
inline T keep(const UnitStencil& st, Index i, T v) {
  return v * T(st.on[i]);
}

/// Double-precision weights: the outer operator of a system that single precision would round.
struct DoubleView {
  const double* d;
  std::array<const double*, kMaxDims> w;
  double link(int a, Index i) const { return w[uz(a)][i]; }
  double diag(Index i) const { return d[i]; }
};

inline WeightStencil weights_of(const Level& lv) {
  WeightStencil st{lv.d.data(), lv.dinv.data(), {}};
  for (int a = 0; a < lv.n; ++a) st.w[uz(a)] = lv.w[uz(a)].data();
  return st;
}

inline UnitStencil unit_of(const Level& lv) {
  return {lv.d.data(), lv.dinv.data(), lv.on.data(), lv.per[0] ? 1.0f : 0.0f};
}

/// Calls f with the level's stencil view (unit masks or weights).
template <class F>
decltype(auto) with_stencil(const Level& lv, F&& f) {
  if (lv.unit) return f(unit_of(lv));
  return f(weights_of(lv));
}

/// sum_i a_i b_i over i in [0, n), in double, as one vectorised loop (omp simd: each lane keeps
/// its partial sum, which also breaks the chain of dependent additions). The vectors come as
/// arguments: read through a lambda's captures, GCC 12 left such loops scalar, at least in the
/// copy that OpenMP outlines for a parallel region (perf annotate of a two-thread solve showed
/// the outer CG's dots, direction and step scalar there, a quarter of the samples). The block
/// kernels below follow the same rule.
template <class T>
inline double dot_line(const T* a, const T* b, Index n) {
  double sum = 0.0;
#pragma omp simd reduction(+ : sum)
  for (Index i = 0; i < n; ++i) sum += double(a[i]) * double(b[i]);
  return sum;
}

/// {c.a, c.b} over i in [0, n), as dot_line.
inline std::array<double, 2> dot2_line(const float* c, const float* a, const float* b, Index n) {
  double ca = 0.0, cb = 0.0;
#pragma omp simd reduction(+ : ca, cb)
  for (Index i = 0; i < n; ++i) {
    ca += double(c[i]) * double(a[i]);
    cb += double(c[i]) * double(b[i]);
  }
  return {ca, cb};
}

/// x = s x on [0, n).
inline void scale_line(float* x, float s, Index n) {
#pragma omp simd
  for (Index i = 0; i < n; ++i) x[i] *= s;
}

/// x = s x + t y on [0, n) (the K-cycle's combination of its two steps).
inline void combine_line(float* x, float s, const float* y, float t, Index n) {
#pragma omp simd
  for (Index i = 0; i < n; ++i) x[i] = s * x[i] + t * y[i];
}

/// y_j = x[index_j] on [0, n).
inline void gather_line(double* y, const double* x, const Index* index, Index n) {
  for (Index j = 0; j < n; ++j) y[j] = x[index[j]];
}

/// y = a - s v on [0, n); returns {y.y, a.a} (the K-cycle's residual after its first step).
inline std::array<double, 2> axpy_norms(float* y, const float* a, float s, const float* v, Index n) {
  double yy = 0.0, aa = 0.0;
#pragma omp simd reduction(+ : yy, aa)
  for (Index i = 0; i < n; ++i) {
    y[i] = a[i] - s * v[i];
    yy += double(y[i]) * double(y[i]);
    aa += double(a[i]) * double(a[i]);
  }
  return {yy, aa};
}

/// The outer FCG's new direction on [0, n): p = z + beta p, or p = z with kFirst (p holds no value
/// then); returns {p.r, p.p, z.z}.
template <bool kFirst>
inline std::array<double, 3> direction_line(float* p, const float* z, const float* r, float beta, Index n) {
  double pr = 0.0, pp = 0.0, zz = 0.0;
#pragma omp simd reduction(+ : pr, pp, zz)
  for (Index i = 0; i < n; ++i) {
    p[i] = kFirst ? z[i] : z[i] + beta * p[i];
    pr += double(p[i]) * double(r[i]);
    pp += double(p[i]) * double(p[i]);
    zz += double(z[i]) * double(z[i]);
  }
  return {pr, pp, zz};
}

/// The outer FCG's step on [0, n): x += alpha p in double, r -= alpha q in single precision;
/// returns r.r.
inline double step_line(double* x, float* r, const float* p, const float* q, double alpha, Index n) {
  const auto alphaf = static_cast<float>(alpha);
  double rr = 0.0;
#pragma omp simd reduction(+ : rr)
  for (Index i = 0; i < n; ++i) {
    x[i] += alpha * double(p[i]);
    r[i] -= alphaf * q[i];
    rr += double(r[i]) * double(r[i]);
  }
  return rr;
}

/// y = A x on the line L; returns the line's sum of x * y (for p^T A p).
template <class T, class St>
inline double apply_line(const LevelLines& lv, const St& st, Index L, const T* x, T* y) {
  const Index e0 = lv.e0, base = L * e0;
  if (lv.n <= 2 && e0 > 1) {  // one loop (multigrid_parts.h, with_axis1_lines)
    double sum = 0.0;
    with_axis1_lines(lv, L, [&](auto p, auto m, Index pb, Index mb) {
      constexpr bool kP = decltype(p)::value, kM = decltype(m)::value;
      const T* xl = x + base;
      auto row = [&](Index i, T nb) {
        y[base + i] = keep(st, base + i, T(st.diag(base + i)) * xl[i] - nb);
        return double(y[base + i]) * double(xl[i]);
      };
      sum += row(0, axis1_at<kP, kM, T>(st, base, pb, mb, x, 0) + axis0_at<T>(st, e0, base, xl, 0));
#pragma omp simd reduction(+ : sum)
      for (Index i = 1; i < e0 - 1; ++i)
        sum += row(i, axis1_at<kP, kM, T>(st, base, pb, mb, x, i) + T(st.link(0, base + i)) * xl[i + 1] +
                          T(st.link(0, base + i - 1)) * xl[i - 1]);
      sum += row(e0 - 1,
                 axis1_at<kP, kM, T>(st, base, pb, mb, x, e0 - 1) + axis0_at<T>(st, e0, base, xl, e0 - 1));
    });
    return sum;
  }
  T* tmp = scratch<T>(e0);
  offaxis_sum<T>(lv, st, L, x, tmp);
  add_axis0<T>(st, e0, base, x + base, tmp);
  for (Index i = 0; i < e0; ++i)
    y[base + i] = keep(st, base + i, T(st.diag(base + i)) * x[base + i] - tmp[i]);
  return dot_line(y + base, x + base, e0);
}

// ---- parallel reductions (for_range: hfgrid/core/parallel_for.h) ----

/// Sums K values over k in [0, count): f(k, acc) adds to acc[0..K).
template <int K, class F>
std::array<double, K> sum_range(Index count, int threads, bool parallel, F&& f) {
  double acc[K] = {};
  if (parallel && threads > 1) {
    spread_team(threads);
#pragma omp parallel for schedule(static) num_threads(threads) reduction(+ : acc[:K])
    for (Index k = 0; k < count; ++k) f(k, acc);
  } else {
    for (Index k = 0; k < count; ++k) f(k, acc);
  }
  std::array<double, K> out{};
  for (int k = 0; k < K; ++k) out[uz(k)] = acc[k];
  return out;
}

/// Sums K values over the blocks of for_blocks (hfgrid/core/parallel_for.h): f(k0, k1) returns the
/// block's sums. The block loop keeps its accumulators in registers (a store through a double*
/// would alias the vectors).
template <int K, class F>
std::array<double, K> sum_blocks(Index count, int threads, bool parallel, F&& f) {
  const Index blocks = (count + kBlockCells - 1) / kBlockCells;
  return sum_range<K>(blocks, threads, parallel, [&](Index blk, double* acc) {
    const std::array<double, K> part = f(blk * kBlockCells, std::min(count, (blk + 1) * kBlockCells));
    for (int k = 0; k < K; ++k) acc[k] += part[uz(k)];
  });
}

}  // namespace hfgrid::multigrid
