// The pieces of an aggregation multigrid on a structured n-D grid that the core's multigrid solver
// (multigrid_solver.h, host/core/src/multigrid/) and the emulator's W-cycle preconditioner
// (emulator/src/grid_preconditioner.h) share, so that the mathematics both use is written once:
//
//  - the levels' line structure (LevelLines): the x-lines of grid_lines.h with their smoother
//    colouring, and the 2^n-box coarsening (extents halved, rounded up) as maps between the lines
//    of a level and those of the next coarser one;
//  - the weighted 2n-point stencil as a matrix (link_of reads a link off a matrix column,
//    incident_links sums the links of a cell) and as views (WeightStencil);
//  - the line kernels: the off-axis and axis-0 neighbour sums, red-black Gauss-Seidel with the
//    ordered sweep where red-black is not a colouring, and the piecewise-constant prolongation;
//  - the Galerkin coarse stencil P^T A P of piecewise-constant aggregation (aggregate_links);
//  - the coarsest level's Cholesky solve (CoarsestSolve).
//
// A stencil view St gives (A x)_i = St::diag(i) x_i - sum over the links of i of
// St::link(a, i) x_neighbour, where link(a, i) is the weight of the link from cell i to its +1
// neighbour along axis a (the wrap link of a periodic axis is stored at the axis' last cell; a
// link to an inactive cell or across a non-periodic face is 0), and St::inv(i) = 1 / diag(i).
//
// What the two users do differently (and why) is said where they differ: the solver's K-cycle,
// its fine level of unit weights and its double-precision outer operator are in
// host/core/src/multigrid/; the emulator's Newton matrix m I + alpha G, its fixed W-cycle and
// its floating components kept off the coarse levels are in emulator/src/grid_preconditioner.h.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <type_traits>
#include <vector>

#include "hfgrid/core/grid.h"
#include "hfgrid/core/parallel_for.h"

namespace hfgrid::multigrid {

/// "No neighbour line": the face of a non-periodic axis (the ghost ring is in the clamp term).
inline constexpr Index kNone = -1;
/// Sentinel that equals no cell-index difference.
inline constexpr Index kNoDelta = std::numeric_limits<Index>::min();

inline std::size_t uz(Index i) { return static_cast<std::size_t>(i); }

/// A per-thread work array of at least n elements (the line kernels' temporary line).
template <class T>
T* scratch(Index n) {
  thread_local std::vector<T> buf;
  if (static_cast<Index>(buf.size()) < n) buf.resize(static_cast<std::size_t>(n));
  return buf.data();
}

/// How the smoother orders a level on which red-black is not a colouring (the wrap link of a
/// periodic axis of odd extent joins two cells of one colour).
enum class SeamOrder : std::uint8_t {
  /// Only the lines on the last layer of an odd periodic axis >= 1 are swept in order, after both
  /// colours; an odd periodic x axis stays in the red-black sweep (its two line ends, one colour,
  /// are updated in the same order before and after the coarse correction: the cycle is then not
  /// exactly symmetric, which a flexible outer Krylov method tolerates). The core's solver.
  SeamLines,
  /// Every line of such a level is swept in order, forward before and backward after the coarse
  /// correction, so the smoother is exactly symmetric (an outer PCG needs that). The emulator.
  WholeLevel,
};

/// One level of the hierarchy: a structured grid with all the fine grid's axes (a coarse axis may
/// shrink to extent 1), processed line by line along axis 0.
struct LevelLines {
  int n = 1;
  std::array<Index, kMaxDims> e{}, s{};
  std::array<bool, kMaxDims> per{};
  Index cells = 0, e0 = 1, lines = 0;
  /// Per line: parity of the coordinates of axes >= 1, or 2 for a line swept in order (seq_lines,
  /// after both colours; see SeamOrder).
  std::vector<std::uint8_t> line_colour;
  std::vector<Index> seq_lines;
  /// [L * (n - 1) + a - 1]: first cell of the neighbour line along axis a, or kNone.
  std::vector<Index> line_plus, line_minus;
  /// First cell of the coarse line that line L restricts to (all levels but the coarsest).
  std::vector<Index> parent_base;
  /// Lines of the finer level that restrict to line L (levels >= 1), CSR-style, ascending.
  std::vector<Index> child_begin, child_lines;

  /// The x-lines of the grid with extents e (grid_lines.h) and the smoother's colouring.
  void init(int dims, const std::array<Index, kMaxDims>& extents, const std::array<bool, kMaxDims>& periodic,
            SeamOrder order);
  Index line_coord(Index line, int a) const { return (line * e0 / s[uz(a)]) % e[uz(a)]; }
};

/// Makes c the level of the 2^n boxes of f (each extent halved, rounded up; the same periodic
/// axes) and links the two: c.child_begin / c.child_lines and f.parent_base.
void coarsen_lines(LevelLines& f, LevelLines& c, SeamOrder order);

// ---- the stencil as a matrix ----

/// Which link of the cell at coordinates xc a cell-index difference `delta` (to another cell of
/// a matrix column) is: the +1 link along `axis`, stored at this cell (`twice`: a periodic axis of
/// extent 2, where the two links join the same pair, each carrying half of the entry), the -1 link
/// (stored at the neighbour, as its +1 link), or none (axis -1: not a grid neighbour).
struct LinkOf {
  int axis = -1;
  bool plus = false;
  bool twice = false;
};
inline LinkOf link_of(const LevelLines& lv, const std::array<Index, kMaxDims>& xc, Index delta) {
  for (int a = 0; a < lv.n; ++a) {
    const Index ea = lv.e[uz(a)], sa = lv.s[uz(a)], xa = xc[uz(a)];
    const Index plus = xa + 1 < ea ? sa : (lv.per[uz(a)] ? -(ea - 1) * sa : kNoDelta);
    const Index minus = xa >= 1 ? -sa : (lv.per[uz(a)] ? (ea - 1) * sa : kNoDelta);
    if (delta == plus) return {a, true, plus == minus};
    if (delta == minus) return {a, false, false};
  }
  return {};
}

/// Sum, in double, of the weights of the 2n links of cell i of line L; w(a, cell) is the weight of
/// the +1 link along a stored at `cell` (0 across a non-periodic face).
template <class W>
double incident_links(const LevelLines& lv, Index L, Index i, W&& w) {
  const Index base = L * lv.e0, c = base + i;
  double links = 0.0;
  if (lv.e0 > 1) links += w(0, c) + (i > 0 ? w(0, c - 1) : w(0, base + lv.e0 - 1));
  for (int a = 1; a < lv.n; ++a) {
    const Index mb = lv.line_minus[uz(L * (lv.n - 1) + a - 1)];
    links += w(a, c) + (mb == kNone ? 0.0 : w(a, mb + i));
  }
  return links;
}

/// Single-precision weights with their diagonal and its inverse.
struct WeightStencil {
  const float* d;
  const float* dinv;
  std::array<const float*, kMaxDims> w;
  float link(int a, Index i) const { return w[uz(a)][i]; }
  float diag(Index i) const { return d[i]; }
  float inv(Index i) const { return dinv[i]; }
};

/// The weight of the wrap link of a line along axis 0, stored at its last cell `last` (0 unless
/// axis 0 is periodic). A view whose link() does not read weights overloads this.
template <class St>
inline auto wrap_link(const St& st, Index last) {
  return st.link(0, last);
}

// ---- stencil kernels on one line ----

/// tmp[i] = sum over the links of axes >= 1 of link * x_neighbour, for the line L.
template <class T, class St>
inline void offaxis_sum(const LevelLines& lv, const St& st, Index L, const T* x, T* tmp) {
  const Index e0 = lv.e0, base = L * e0;
  for (Index i = 0; i < e0; ++i) tmp[i] = T(0);
  for (int a = 1; a < lv.n; ++a) {
    const Index pb = lv.line_plus[uz(L * (lv.n - 1) + a - 1)];
    const Index mb = lv.line_minus[uz(L * (lv.n - 1) + a - 1)];
    if (pb != kNone && mb != kNone) {
      for (Index i = 0; i < e0; ++i)
        tmp[i] += T(st.link(a, base + i)) * x[pb + i] + T(st.link(a, mb + i)) * x[mb + i];
    } else if (pb != kNone) {
      for (Index i = 0; i < e0; ++i) tmp[i] += T(st.link(a, base + i)) * x[pb + i];
    } else if (mb != kNone) {
      for (Index i = 0; i < e0; ++i) tmp[i] += T(st.link(a, mb + i)) * x[mb + i];
    }
  }
}

/// Adds the axis-0 links of the line starting at `base` to tmp.
template <class T, class St>
inline void add_axis0(const St& st, Index e0, Index base, const T* xl, T* tmp) {
  if (e0 == 1) return;
  const Index last = base + e0 - 1;
  tmp[0] += T(st.link(0, base)) * xl[1] + T(wrap_link(st, last)) * xl[e0 - 1];
  for (Index i = 1; i + 1 < e0; ++i)
    tmp[i] += T(st.link(0, base + i)) * xl[i + 1] + T(st.link(0, base + i - 1)) * xl[i - 1];
  tmp[e0 - 1] += T(wrap_link(st, last)) * xl[0] + T(st.link(0, last - 1)) * xl[e0 - 2];
}

/// Axis-0 neighbour sum of cell i of a line (any i, with the wrap).
template <class T, class St>
inline T axis0_at(const St& st, Index e0, Index base, const T* xl, Index i) {
  if (e0 == 1) return T(0);
  const T left =
      i > 0 ? T(st.link(0, base + i - 1)) * xl[i - 1] : T(wrap_link(st, base + e0 - 1)) * xl[e0 - 1];
  const T right = i + 1 < e0 ? T(st.link(0, base + i)) * xl[i + 1] : T(wrap_link(st, base + e0 - 1)) * xl[0];
  return left + right;
}

// ---- the same kernels in one loop over a line of a level of at most two axes ----
// On such a level a line has at most two neighbour lines (along axis 1), so a cell's whole
// neighbour sum is one expression: the line kernels below compute it in the loop that uses it,
// where the n-D kernels first add the off-axis terms into a temporary line (offaxis_sum) and the
// axis-0 terms into it again (add_axis0).

/// f(P, M, pb, mb) for the line L of a level of one or two axes, with P (M) std::true_type where
/// the line has a neighbour line at +1 (-1) along axis 1, whose first cell is pb (mb).
template <class F>
inline void with_axis1_lines(const LevelLines& lv, Index L, F&& f) {
  const Index pb = lv.n == 2 ? lv.line_plus[uz(L)] : kNone;
  const Index mb = lv.n == 2 ? lv.line_minus[uz(L)] : kNone;
  if (pb != kNone && mb != kNone)
    f(std::true_type{}, std::true_type{}, pb, mb);
  else if (pb != kNone)
    f(std::true_type{}, std::false_type{}, pb, mb);
  else if (mb != kNone)
    f(std::false_type{}, std::true_type{}, pb, mb);
  else
    f(std::false_type{}, std::false_type{}, pb, mb);
}

/// The axis-1 neighbour sum of cell base + i (P, M: with_axis1_lines).
template <bool P, bool M, class T, class St>
inline T axis1_at(const St& st, Index base, Index pb, Index mb, const T* x, Index i) {
  T sum = T(0);
  if constexpr (P) sum += T(st.link(1, base + i)) * x[pb + i];
  if constexpr (M) sum += T(st.link(1, mb + i)) * x[mb + i];
  return sum;
}

// Eight cells at a time (GCC's and Clang's vector extensions; the baseline x86-64 build runs
// them as two SSE halves). No function takes or returns such a vector, so the baseline and the
// x86-64-v3 builds of the core agree on every function's ABI.
using Mask8 = std::int32_t __attribute__((vector_size(32)));

/// xl[i] = tmp[i] for the cells 1 <= i < last of colour `start` (i % 2 == start), eight cells at
/// a time on the bits: red-black Gauss-Seidel stores every other cell, which GCC 12 does not
/// vectorise (a store under a condition is control flow in the loop). Computing the new values
/// straight into the line would save this pass but stalls: the next vector's load of its left
/// neighbours partly overlaps the store just made, which the store buffer cannot forward.
inline void blend_colour(const float* tmp, float* xl, Index last, Index start) {
  Mask8 keep_new;
  for (int k = 0; k < 8; ++k) keep_new[k] = ((1 + k) & 1) == start ? -1 : 0;  // the lane of cell 1 + k
  Index i = 1;
  for (; i + 8 <= last; i += 8) {
    Mask8 v, old;
    std::memcpy(&v, tmp + i, sizeof v);
    std::memcpy(&old, xl + i, sizeof old);
    old = (v & keep_new) | (old & ~keep_new);
    std::memcpy(xl + i, &old, sizeof old);
  }
  for (; i < last; ++i)
    if ((i & 1) == start) xl[i] = tmp[i];
}

/// The cells 1 <= i < last of colour `start` of the line at `base` take their Gauss-Seidel values
/// (b_i + tmp_i + the axis-0 links) / d_i; the other cells keep theirs. A cell of one colour reads
/// only neighbours of the other colour on its line, which this half sweep does not change: every
/// new value is computed into tmp (a loop that only reads the line, so it vectorises), then
/// blended into the line.
template <class St>
inline void gs_interior(const St& st, Index base, const float* bl, float* tmp, float* xl, Index last,
                        Index start) {
  for (Index i = 1; i < last; ++i)
    tmp[i] = st.inv(base + i) *
             (bl[i] + tmp[i] + st.link(0, base + i) * xl[i + 1] + st.link(0, base + i - 1) * xl[i - 1]);
  blend_colour(tmp, xl, last, start);
}

/// gs_line on a level of one or two axes: the new value of every inner cell in one loop, then
/// the blend of gs_interior.
template <class St>
void gs_line_2d(const LevelLines& lv, const St& st, const float* b, float* x, Index L, Index start) {
  const Index e0 = lv.e0, base = L * e0, last = e0 - 1;
  float* xl = x + base;
  const float* bl = b + base;
  with_axis1_lines(lv, L, [&](auto p, auto m, Index pb, Index mb) {
    constexpr bool kP = decltype(p)::value, kM = decltype(m)::value;
    auto off = [&](Index i) { return axis1_at<kP, kM, float>(st, base, pb, mb, x, i); };
    if (e0 == 1) {
      if (start == 0) xl[0] = st.inv(base) * (bl[0] + off(0));
      return;
    }
    if (start == 0) xl[0] = st.inv(base) * (bl[0] + off(0) + axis0_at<float>(st, e0, base, xl, 0));
    float* tmp = scratch<float>(e0);
    for (Index i = 1; i < last; ++i)
      tmp[i] = st.inv(base + i) *
               (bl[i] + off(i) + st.link(0, base + i) * xl[i + 1] + st.link(0, base + i - 1) * xl[i - 1]);
    blend_colour(tmp, xl, last, start);
    if ((last & 1) == start)
      xl[last] = st.inv(base + last) * (bl[last] + off(last) + axis0_at<float>(st, e0, base, xl, last));
  });
}

/// One Gauss-Seidel half sweep of colour c (0 or 1) on the line L (of colour 0 or 1): eq. (5) of
/// Connolly & Grupen 1993 with the row of A in place of the 1/4 average, cells of one parity at a
/// time. With `zero_guess`, x is taken as zero on entry (and need not be): the first half sweep of
/// a cycle then reads no neighbours.
template <class St>
void gs_line(const LevelLines& lv, const St& st, const float* b, float* x, Index L, int c, bool zero_guess) {
  const Index e0 = lv.e0;
  const int colour = lv.line_colour[uz(L)];
  const Index base = L * e0;
  float* xl = x + base;
  const float* bl = b + base;
  const Index start = (c + colour) & 1;
  if (zero_guess) {
    if (colour == 2) {
      std::fill(xl, xl + e0, 0.0f);
      return;
    }
    // x_i = b_i / d_i on the cells of this colour, 0 on the others (as blend_colour, on the bits)
    Mask8 keep_new;
    for (int k = 0; k < 8; ++k) keep_new[k] = (k & 1) == start ? -1 : 0;  // the lane of cell k
    Index i = 0;
    for (; i + 8 <= e0; i += 8) {
      float v[8];
      for (int k = 0; k < 8; ++k) v[k] = st.inv(base + i + k) * bl[i + k];
      Mask8 bits;
      std::memcpy(&bits, v, sizeof bits);
      bits &= keep_new;
      std::memcpy(xl + i, &bits, sizeof bits);
    }
    for (; i < e0; ++i) xl[i] = (i & 1) == start ? st.inv(base + i) * bl[i] : 0.0f;
    // the two ends of an odd periodic line share colour 0: the last reads the new first
    if (e0 > 1 && start == 0 && (e0 & 1) == 1)
      xl[e0 - 1] = st.inv(base + e0 - 1) * (bl[e0 - 1] + wrap_link(st, base + e0 - 1) * xl[0]);
    return;
  }
  if (colour == 2) return;
  if (lv.n <= 2) {
    gs_line_2d(lv, st, b, x, L, start);
    return;
  }
  // The off-axis neighbour sums first (this loop only reads other lines, so it vectorises), then
  // the cells of this colour take their new values in place (gs_interior). The two ends of an
  // odd periodic line share a colour: the last cell is updated after the first and reads its new
  // value, as an ordered sweep would.
  float* tmp = scratch<float>(e0);
  offaxis_sum<float>(lv, st, L, x, tmp);
  if (e0 == 1) {
    if (start == 0) xl[0] = st.inv(base) * (bl[0] + tmp[0]);
    return;
  }
  const Index last = e0 - 1;
  if (start == 0) xl[0] = st.inv(base) * (bl[0] + tmp[0] + axis0_at<float>(st, e0, base, xl, 0));
  gs_interior(st, base, bl, tmp, xl, last, start);
  if ((last & 1) == start)
    xl[last] = st.inv(base + last) * (bl[last] + tmp[last] + axis0_at<float>(st, e0, base, xl, last));
}

/// The half sweep of colour c over every line of colour 0 and 1.
template <class St>
void gs_colour(const LevelLines& lv, const St& st, int threads, const float* b, float* x, int c,
               bool zero_guess) {
  for_range(lv.lines, threads, lv.cells >= kParallelCells,
            [&](Index L) { gs_line(lv, st, b, x, L, c, zero_guess); });
}

/// first(L) for every line, and second(L) for every line once first() has run on every line
/// within `lag` lines of L, in one pass over the lines: first(t), then second(t - lag). When
/// second(M) reads only the values first() wrote on the lines within `lag` of M (and its own),
/// and first(t) only values second() has not yet changed there, the result is that of two
/// passes, with each line's data still in cache for the second. On several threads each takes a
/// block of lines, and second() on the `lag` lines at either edge of a block waits for a barrier
/// (its neighbours in the next block are another thread's).
template <class First, class Second>
void lagged_pair(Index lines, Index lag, int threads, bool parallel, First&& first, Second&& second) {
  auto block = [&](Index a, Index b, bool defer_low, bool defer_high, Index& lo, Index& hi) {
    lo = std::min(defer_low ? a + lag : a, b);
    hi = std::max(defer_high ? b - lag : b, lo);
    for (Index t = a; t < b + lag; ++t) {
      if (t < b) first(t);
      const Index m = t - lag;
      if (m >= lo && m < hi) second(m);
    }
  };
#ifdef _OPENMP
  if (parallel && threads > 1) {
    spread_team(threads);
#pragma omp parallel num_threads(threads)
    {
      const Index k = omp_get_thread_num(), nt = omp_get_num_threads();
      const Index a = lines * k / nt, b = lines * (k + 1) / nt;
      Index lo = a, hi = b;
      block(a, b, k > 0, k + 1 < nt, lo, hi);
#pragma omp barrier
      for (Index m = a; m < lo; ++m) second(m);
      for (Index m = hi; m < b; ++m) second(m);
    }
    return;
  }
#else
  (void)threads;
  (void)parallel;
#endif
  Index lo = 0, hi = lines;
  block(0, lines, false, false, lo, hi);
}

/// Gauss-Seidel in order over the lines of colour 2 (seq_lines), cell by cell; backward reverses
/// both orders.
template <class St>
void gs_sequential(const LevelLines& lv, const St& st, const float* b, float* x, bool forward) {
  const Index e0 = lv.e0;
  const auto nseq = static_cast<Index>(lv.seq_lines.size());
  float* tmp = scratch<float>(e0);
  for (Index k = 0; k < nseq; ++k) {
    const Index L = lv.seq_lines[uz(forward ? k : nseq - 1 - k)];
    const Index base = L * e0;
    offaxis_sum<float>(lv, st, L, x, tmp);
    float* xl = x + base;
    for (Index j = 0; j < e0; ++j) {
      const Index i = forward ? j : e0 - 1 - j;
      xl[i] = st.inv(base + i) * (b[base + i] + tmp[i] + axis0_at<float>(st, e0, base, xl, i));
    }
  }
}

/// The smoother: forward (before the coarse correction) colour 0, colour 1, then the ordered
/// lines; backward (after it) the same in reverse, the adjoint sweep. `zero_guess`: see gs_colour.
template <class St>
void gauss_seidel(const LevelLines& lv, const St& st, int threads, const float* b, float* x, bool forward,
                  bool zero_guess) {
  // Both colours in one pass over the lines (lagged_pair) where every line of a cell's neighbours
  // is within `lag` lines of its own: no line swept in order, no periodic axis >= 1 (its wrap
  // joins the first and the last lines). The cells updated, and the values each update reads,
  // are those of the two passes.
  bool lagged = lv.seq_lines.empty();
  Index lag = 0;
  for (int a = 1; a < lv.n; ++a) {
    lagged = lagged && !lv.per[uz(a)];
    lag = std::max(lag, lv.s[uz(a)] / lv.e0);
  }
  if (lagged) {
    const int c1 = forward ? 0 : 1;
    lagged_pair(
        lv.lines, lag, threads, lv.cells >= kParallelCells,
        [&](Index L) { gs_line(lv, st, b, x, L, c1, zero_guess && forward); },
        [&](Index L) { gs_line(lv, st, b, x, L, 1 - c1, false); });
    return;
  }
  if (forward) {
    gs_colour(lv, st, threads, b, x, 0, zero_guess);
    gs_colour(lv, st, threads, b, x, 1, false);
    gs_sequential(lv, st, b, x, true);
  } else {
    gs_sequential(lv, st, b, x, false);
    gs_colour(lv, st, threads, b, x, 1, false);
    gs_colour(lv, st, threads, b, x, 0, false);
  }
}

/// x += P xc on the fine level f: each cell adds the value of its box (piecewise-constant
/// prolongation); with `keep`, cell i adds keep[i] times it.
inline void prolong_add(const LevelLines& f, int threads, const float* xc, float* x,
                        const float* keep = nullptr) {
  // By pairs of cells of one box (a loop over i / 2 does not vectorise).
  const Index pairs = f.e0 / 2;
  auto line = [&](Index L, auto weight) {
    const Index base = L * f.e0, pbase = f.parent_base[uz(L)];
    for (Index j = 0; j < pairs; ++j) {
      const float v = xc[pbase + j];
      x[base + 2 * j] += weight(base + 2 * j) * v;
      x[base + 2 * j + 1] += weight(base + 2 * j + 1) * v;
    }
    if (f.e0 & 1) x[base + f.e0 - 1] += weight(base + f.e0 - 1) * xc[pbase + pairs];
  };
  const bool par = f.cells >= kParallelCells;
  if (keep == nullptr) {
    for_range(f.lines, threads, par, [&](Index L) { line(L, [](Index) { return 1.0f; }); });
  } else {
    for_range(f.lines, threads, par, [&](Index L) { line(L, [keep](Index i) { return keep[i]; }); });
  }
}

// ---- Galerkin coarsening ----

/// The links of the Galerkin operator P^T A P with piecewise-constant P (Braess 1995, "Towards
/// algebraic multigrid for elliptic problems of second order", Computing 55): a fine link between
/// two boxes adds its weight to the coarse link between them, a link inside a box cancels.
/// cw[a] (c.cells values, zero on entry) receives the coarse +1 links. Only the fine cells with
/// kept(fc) contribute; on_cell(fc, cc) is called for each of them with its coarse cell, for the
/// diagonal terms that add up (clamp, mass). link(a, fc): the fine weight. The contributions to
/// each coarse cell are summed in ascending fine-cell order.
template <class Kept, class Link, class OnCell>
void aggregate_links(const LevelLines& f, const LevelLines& c, int threads, Kept&& kept, Link&& link,
                     OnCell&& on_cell, const std::array<float*, kMaxDims>& cw) {
  const int n = f.n;
  for_range(c.lines, threads, f.cells >= kParallelCells, [&](Index L) {
    const Index cbase = L * c.e0;
    for (Index k = c.child_begin[uz(L)]; k < c.child_begin[uz(L + 1)]; ++k) {
      const Index fl = c.child_lines[uz(k)];
      const Index fbase = fl * f.e0;
      std::array<bool, kMaxDims> cross{};
      for (int a = 1; a < n; ++a) {
        const Index xa = f.line_coord(fl, a), ea = f.e[uz(a)];
        cross[uz(a)] = xa + 1 < ea ? (xa & 1) == 1 : (f.per[uz(a)] && xa / 2 != 0);
      }
      for (Index i = 0; i < f.e0; ++i) {
        const Index fc = fbase + i, cc = cbase + i / 2;
        if (!kept(fc)) continue;
        on_cell(fc, cc);
        const bool cross0 = i + 1 < f.e0 ? (i & 1) == 1 : (f.per[0] && i / 2 != 0);
        if (cross0) cw[0][uz(cc)] += link(0, fc);
        for (int a = 1; a < n; ++a)
          if (cross[uz(a)]) cw[uz(a)][uz(cc)] += link(a, fc);
      }
    }
  });
}

// ---- the coarsest level ----

/// Cholesky of the coarsest level's matrix on its cells with a positive diagonal: dense up to 512
/// of them (Eigen's LLT), sparse above (a level where the coarsening stopped early): Eigen's
/// SimplicialLDLT up to 2 048 cells, CHOLMOD's simplicial LDL' above, both with AMD ordering,
/// CHOLMOD loaded at the first such factorisation (see multigrid_parts.cpp for why each).
class CoarsestSolve {
 public:
  CoarsestSolve();
  ~CoarsestSolve();
  CoarsestSolve(CoarsestSolve&&) noexcept;
  CoarsestSolve& operator=(CoarsestSolve&&) noexcept;
  CoarsestSolve(const CoarsestSolve&) = delete;
  CoarsestSolve& operator=(const CoarsestSolve&) = delete;

  /// Factors the matrix of the stencil diag(c), link(a, c) (double values) on lv. Returns false if
  /// it is not positive definite. Throws hfgrid::Error when a sparse factorisation needs CHOLMOD
  /// and it cannot be loaded, or runs out of memory.
  template <class Diag, class Link>
  bool factor(const LevelLines& lv, Diag&& diag, Link&& link);
  /// x = A^{-1} b on the factored cells, 0 on the others (x, b: lv.cells values).
  void solve(const float* b, float* x);

 private:
  struct SparseFactor;  // CHOLMOD's workspace, factor and solve vectors (multigrid_parts.cpp)
  struct SmallFactor;   // Eigen's SimplicialLDLT
  bool factor_entries(std::vector<Eigen::Triplet<double>>& entries);

  Index level_cells_ = 0;
  std::vector<Index> cells_;
  std::vector<Index> index_;
  bool dense_ = true;
  bool small_ = false;  ///< sparse, by SmallFactor
  Eigen::LLT<Eigen::MatrixXd> llt_;
  std::unique_ptr<SparseFactor> sparse_;
  std::unique_ptr<SmallFactor> small_factor_;
  Eigen::VectorXd rhs_;
};

template <class Diag, class Link>
bool CoarsestSolve::factor(const LevelLines& lv, Diag&& diag, Link&& link) {
  level_cells_ = lv.cells;
  cells_.clear();
  index_.assign(uz(lv.cells), -1);
  for (Index c = 0; c < lv.cells; ++c)
    if (diag(c) > 0.0) {
      index_[uz(c)] = static_cast<Index>(cells_.size());
      cells_.push_back(c);
    }
  const auto m = static_cast<Eigen::Index>(cells_.size());
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(uz(m * (2 * lv.n + 1)));
  for (Eigen::Index k = 0; k < m; ++k) {
    const Index c = cells_[uz(k)];
    entries.emplace_back(k, k, diag(c));
    const Index line = c / lv.e0, i = c % lv.e0;
    for (int ax = 0; ax < lv.n; ++ax) {
      Index nb = kNone;
      if (ax == 0) {
        if (lv.e0 > 1) nb = i + 1 < lv.e0 ? c + 1 : (lv.per[0] ? c - (lv.e0 - 1) : kNone);
      } else {
        const Index pl = lv.line_plus[uz(line * (lv.n - 1) + ax - 1)];
        nb = pl == kNone ? kNone : pl + i;
      }
      const double wgt = link(ax, c);
      if (nb == kNone || wgt == 0.0 || index_[uz(nb)] < 0) continue;
      entries.emplace_back(k, index_[uz(nb)], -wgt);
      entries.emplace_back(index_[uz(nb)], k, -wgt);
    }
  }
  return factor_entries(entries);
}

}  // namespace hfgrid::multigrid
