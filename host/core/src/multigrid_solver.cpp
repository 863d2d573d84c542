// Aggregation multigrid (2^n boxes, Galerkin coarse stencils, K-cycle) preconditioning a flexible
// CG, matrix-free on the structured grid. See multigrid_solver.h for the method and its sources.
#include "hfgrid/core/multigrid_solver.h"

#include "hfgrid/core/grid_lines.h"
#include "hfgrid/core/parallel_for.h"

#include <omp.h>
#include <sys/mman.h>

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <new>
#include <string>
#include <type_traits>
#include <vector>

#include "hfgrid/core/error.h"

namespace hfgrid {

namespace {

using Clock = std::chrono::steady_clock;

/// Kernels on levels with fewer cells than this run on one thread (OpenMP start-up would dominate).
constexpr Index kParallelCells = 65536;
/// "No neighbour line": the face of a non-periodic axis (the ghost ring is in the clamp term).
constexpr Index kNone = -1;
/// Sentinel that equals no cell-index difference.
constexpr Index kNoDelta = std::numeric_limits<Index>::min();

template <class T>
T* scratch(Index n) {
  thread_local std::vector<T> buf;
  if (static_cast<Index>(buf.size()) < n) buf.resize(static_cast<std::size_t>(n));
  return buf.data();
}

inline std::size_t uz(Index i) { return static_cast<std::size_t>(i); }

/// Allocator of the large work arrays: no zero-fill on resize (every array is written before it
/// is read), and transparent huge pages for arrays of 4 MiB or more, since first-touch page
/// faults cost as much as a few multigrid cycles on virtual machines.
template <class T>
struct BufferAllocator {
  using value_type = T;
  BufferAllocator() = default;
  template <class U>
  BufferAllocator(const BufferAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    constexpr std::size_t kHuge = std::size_t{2} << 20;
    void* p = nullptr;
    if (bytes >= 2 * kHuge) {
      if (posix_memalign(&p, kHuge, (bytes + kHuge - 1) / kHuge * kHuge) != 0) throw std::bad_alloc();
      madvise(p, (bytes + kHuge - 1) / kHuge * kHuge, MADV_HUGEPAGE);  // a hint; failure is harmless
    } else {
      p = std::malloc(bytes > 0 ? bytes : 1);
      if (p == nullptr) throw std::bad_alloc();
    }
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t) noexcept { std::free(p); }
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;  // default-initialise: no zero-fill
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
  template <class U>
  bool operator==(const BufferAllocator<U>&) const noexcept {
    return true;
  }
};
template <class T>
using Buffer = std::vector<T, BufferAllocator<T>>;

/// One level of the hierarchy: a structured grid with all the fine grid's axes (a coarse axis may
/// shrink to extent 1), processed line by line along axis 0.
struct Level {
  int n = 1;
  std::array<Index, kMaxDims> e{}, s{};
  std::array<bool, kMaxDims> per{};
  Index cells = 0, e0 = 1, lines = 0;
  /// Per line: parity of the coordinates of axes >= 1, or 2 for a line on the last layer of an odd
  /// periodic axis (its wrap link joins cells of one parity): such lines are swept in order.
  std::vector<std::uint8_t> line_colour;
  std::vector<Index> seq_lines;
  /// [L * (n - 1) + a - 1]: first cell of the neighbour line along axis a, or kNone.
  std::vector<Index> line_plus, line_minus;
  /// First cell of the coarse line that line L restricts to (all levels but the coarsest).
  std::vector<Index> parent_base;
  /// Lines of the finer level that restrict to line L (levels >= 1), CSR-style.
  std::vector<Index> child_begin, child_lines;

  // The stencil in single precision: (A x)_i = d_i x_i - sum over links w x_neighbour.
  Buffer<float> d, dinv;
  std::vector<Buffer<float>> w;  ///< w[a][i]: weight of the link from i to its +1 neighbour along a

  /// Unit-weight form of the same stencil (fine level of an assembled system; d, dinv, w empty).
  bool unit = false;
  Buffer<std::uint8_t> mask, deg;
  std::vector<float> inv_table;

  Buffer<float> x, b, v, rt, c2, wv;  // work vectors (not zero-filled)
  bool krylov = false;                ///< solved by the K-cycle (two Krylov steps) from the finer level
  Index active = 0;

  Index line_coord(Index line, int a) const { return (line * e0 / s[uz(a)]) % e[uz(a)]; }
  float link_at(int a, Index i) const { return unit ? float((mask[uz(i)] >> a) & 1u) : w[uz(a)][uz(i)]; }
  float diag_at(Index i) const { return unit ? float(deg[uz(i)]) : d[uz(i)]; }
};

/// The fine stencil in double precision (kept only when single precision would round it).
struct DoubleStencil {
  std::vector<double> d;
  std::vector<std::vector<double>> w;
};

void init_geometry(Level& lv, int n, const std::array<Index, kMaxDims>& e,
                   const std::array<bool, kMaxDims>& per) {
  GridLines g = GridLines::make(n, e, per);
  lv.n = n;
  lv.e = e;
  lv.per = per;
  lv.s = g.s;
  lv.cells = g.cells;
  lv.e0 = g.e0;
  lv.lines = g.lines;
  lv.line_plus = std::move(g.plus);
  lv.line_minus = std::move(g.minus);
  // colour 2: a line on the seam of an odd periodic axis, relaxed sequentially after both colours
  lv.line_colour.assign(uz(lv.lines), 0);
  lv.seq_lines.clear();
  for (Index L = 0; L < lv.lines; ++L) {
    lv.line_colour[uz(L)] = g.odd_seam[uz(L)] ? 2 : g.parity[uz(L)];
    if (g.odd_seam[uz(L)]) lv.seq_lines.push_back(L);
  }
}

// ---- parallel loops (for_range: hfgrid/core/parallel_for.h) ----

/// Sums K values over k in [0, count): f(k, acc) adds to acc[0..K).
template <int K, class F>
std::array<double, K> sum_range(Index count, int threads, bool parallel, F&& f) {
  double acc[K] = {};
  if (parallel && threads > 1) {
#pragma omp parallel for schedule(static) num_threads(threads) reduction(+ : acc[:K])
    for (Index k = 0; k < count; ++k) f(k, acc);
  } else {
    for (Index k = 0; k < count; ++k) f(k, acc);
  }
  std::array<double, K> out{};
  for (int k = 0; k < K; ++k) out[uz(k)] = acc[k];
  return out;
}

/// Sums K values over blocks of [0, count): f(k0, k1) returns the block's sums. The block loop
/// keeps its accumulators in registers (a store through a double* would alias the vectors).
template <int K, class F>
std::array<double, K> sum_blocks(Index count, int threads, bool parallel, F&& f) {
  constexpr Index kBlock = 4096;
  const Index blocks = (count + kBlock - 1) / kBlock;
  return sum_range<K>(blocks, threads, parallel, [&](Index blk, double* acc) {
    const std::array<double, K> part = f(blk * kBlock, std::min(count, (blk + 1) * kBlock));
    for (int k = 0; k < K; ++k) acc[k] += part[uz(k)];
  });
}

// ---- stencil views ----
//
// (A x)_i = diag_i x_i - sum over the links of i of link * x_neighbour, where link(a, i) is the
// weight of the link from cell i to its +1 neighbour along axis a (the wrap link of a periodic
// axis is stored at the last cell; a link to an inactive cell or across a non-periodic face is 0).

/// Single-precision weights (every coarse level; the fine level of a weighted system).
struct WeightStencil {
  const float* d;
  const float* dinv;
  std::array<const float*, kMaxDims> w;
  float link(int a, Index i) const { return w[uz(a)][i]; }
  float diag(Index i) const { return d[i]; }
  float inv(Index i) const { return dinv[i]; }
};

/// Unit weights, the assembled grid Laplacian: bit a of mask[i] is the link i -> +1 along a and
/// deg[i] the (integer) diagonal. Two bytes a cell instead of 4 (n + 2): the fine level is
/// bandwidth-bound.
struct MaskStencil {
  const std::uint8_t* mask;
  const std::uint8_t* deg;
  const float* inv_table;  // 1 / deg
  float link(int a, Index i) const { return static_cast<float>((mask[i] >> a) & 1u); }
  float diag(Index i) const { return static_cast<float>(deg[i]); }
  float inv(Index i) const { return inv_table[deg[i]]; }
};

/// Double-precision weights: the outer operator of a system that single precision would round.
struct DoubleView {
  const double* d;
  std::array<const double*, kMaxDims> w;
  double link(int a, Index i) const { return w[uz(a)][i]; }
  double diag(Index i) const { return d[i]; }
};

// ---- stencil kernels on one line ----

/// tmp[i] = sum over the links of axes >= 1 of link * x_neighbour, for the line L.
template <class T, class St>
inline void offaxis_sum(const Level& lv, const St& st, Index L, const T* x, T* tmp) {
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
  tmp[0] += T(st.link(0, base)) * xl[1] + T(st.link(0, last)) * xl[e0 - 1];
  for (Index i = 1; i + 1 < e0; ++i)
    tmp[i] += T(st.link(0, base + i)) * xl[i + 1] + T(st.link(0, base + i - 1)) * xl[i - 1];
  tmp[e0 - 1] += T(st.link(0, last)) * xl[0] + T(st.link(0, last - 1)) * xl[e0 - 2];
}

/// Axis-0 neighbour sum of cell i of a line (any i, with the wrap).
template <class T, class St>
inline T axis0_at(const St& st, Index e0, Index base, const T* xl, Index i) {
  if (e0 == 1) return T(0);
  const T left = i > 0 ? T(st.link(0, base + i - 1)) * xl[i - 1] : T(st.link(0, base + e0 - 1)) * xl[e0 - 1];
  const T right = i + 1 < e0 ? T(st.link(0, base + i)) * xl[i + 1] : T(st.link(0, base + e0 - 1)) * xl[0];
  return left + right;
}

/// y = A x on the line L; returns the line's sum of x * y (for p^T A p).
template <class T, class St>
inline double apply_line(const Level& lv, const St& st, Index L, const T* x, T* y) {
  const Index e0 = lv.e0, base = L * e0;
  T* tmp = scratch<T>(e0);
  offaxis_sum<T>(lv, st, L, x, tmp);
  add_axis0<T>(st, e0, base, x + base, tmp);
  double dot = 0.0;
  for (Index i = 0; i < e0; ++i) {
    const T yi = T(st.diag(base + i)) * x[base + i] - tmp[i];
    y[base + i] = yi;
    dot += double(yi) * double(x[base + i]);
  }
  return dot;
}

/// One Gauss-Seidel half sweep of colour c (0 or 1) over the ordinary lines: eq. (5) of Connolly &
/// Grupen 1993 with the row of A in place of the 1/4 average, cells of one parity at a time.
/// With `zero_guess`, x is taken as zero on entry (and need not be): the first half sweep of a
/// cycle then reads no neighbours.
template <class St>
void gs_colour(const Level& lv, const St& st, int threads, const float* b, float* x, int c, bool zero_guess) {
  const Index e0 = lv.e0;
  for_range(lv.lines, threads, lv.cells >= kParallelCells, [&](Index L) {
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
      for (Index i = 0; i < e0; ++i) xl[i] = ((i & 1) == start) ? st.inv(base + i) * bl[i] : 0.0f;
      return;
    }
    if (colour == 2) return;
    float* tmp = scratch<float>(e0);
    offaxis_sum<float>(lv, st, L, x, tmp);
    Index i = start;
    if (i == 0) {
      xl[0] = st.inv(base) * (bl[0] + tmp[0] + axis0_at<float>(st, e0, base, xl, 0));
      i = 2;
    }
    for (; i + 1 < e0; i += 2)
      xl[i] = st.inv(base + i) *
              (bl[i] + tmp[i] + st.link(0, base + i) * xl[i + 1] + st.link(0, base + i - 1) * xl[i - 1]);
    if (i == e0 - 1 && i > 0)
      xl[i] = st.inv(base + i) * (bl[i] + tmp[i] + axis0_at<float>(st, e0, base, xl, i));
  });
}

/// Gauss-Seidel in order over the lines of the last layer of an odd periodic axis.
template <class St>
void gs_sequential(const Level& lv, const St& st, const float* b, float* x, bool forward) {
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

WeightStencil weights_of(const Level& lv) {
  WeightStencil st{lv.d.data(), lv.dinv.data(), {}};
  for (int a = 0; a < lv.n; ++a) st.w[uz(a)] = lv.w[uz(a)].data();
  return st;
}

MaskStencil mask_of(const Level& lv) { return {lv.mask.data(), lv.deg.data(), lv.inv_table.data()}; }

/// Calls f with the level's stencil view (unit masks or weights).
template <class F>
decltype(auto) with_stencil(const Level& lv, F&& f) {
  if (lv.unit) return f(mask_of(lv));
  return f(weights_of(lv));
}

/// The hierarchy and the preconditioner M ~ A^{-1} (one multigrid cycle from a zero guess).
class Hierarchy {
 public:
  Hierarchy(const MultigridParams& params, int threads) : p_(params), threads_(threads) {}

  /// Builds every level from the assembled system. Throws InputError if it is not a grid stencil.
  void build(const LaplaceSystem& system);

  int levels() const { return static_cast<int>(nlevels_); }
  void set_threads(int threads) { threads_ = threads; }
  Level& fine() { return levels_[0]; }
  /// The outer operator in double precision weights when single precision is not exact.
  bool fine_weights_exact() const { return fine_exact_; }
  const DoubleStencil& fine_double() const { return fine_double_; }

  /// x = M b on level l (x, b: level-l vectors; x is overwritten).
  void cycle(int l, const float* b, float* x);

 private:
  template <class T>
  int fill_fine(const LaplaceSystem& sys, Level& lv, T* d, const std::array<T*, kMaxDims>& w);
  void coarsen(Level& f, const std::vector<double>& fclamp, Level& c, std::vector<double>& cclamp);
  void finish_level(Level& lv);
  void make_unit(Level& lv);
  void build_coarsest(const Level& lv);
  double split_box_fraction(const Level& f) const;
  void kcycle(int l);
  void smooth(int l, const float* b, float* x, bool forward, bool zero_guess);
  void residual_restrict(int l, const float* b, const float* x);
  void prolong_add(int l, float* x);
  void coarse_solve(const float* b, float* x);
  bool par(const Level& lv) const { return lv.cells >= kParallelCells; }

  MultigridParams p_;
  int threads_;
  // Levels [0, nlevels_) are in use; the vector keeps the buffers of every level it ever held, so
  // a solver object reused for the next solve allocates (and page-faults) nothing new.
  std::vector<Level> levels_;
  std::size_t nlevels_ = 0;
  std::vector<double> clamp_, cclamp_;
  std::vector<std::uint8_t> act_;
  DoubleStencil fine_double_;
  bool fine_exact_ = true;
  // coarsest level: dense Cholesky on its active cells
  std::vector<Index> coarse_cells_;
  bool coarse_dense_ = true;
  Eigen::LLT<Eigen::MatrixXd> coarse_llt_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> coarse_ldlt_;
  Eigen::VectorXd coarse_rhs_;
};

// Reads the stencil of the fine level off the matrix: column j of the symmetric matrix is row j,
// its off-diagonals are the links of unknown j. Returns 0, or 1 for a link to a non-neighbour,
// 2 for a positive off-diagonal, 4 when T = float rounds a value.
template <class T>
int Hierarchy::fill_fine(const LaplaceSystem& sys, Level& lv, T* d, const std::array<T*, kMaxDims>& w) {
  const int n = lv.n;
  const int* outer = sys.a.outerIndexPtr();
  const int* inner = sys.a.innerIndexPtr();
  const double* val = sys.a.valuePtr();
  const bool compressed = sys.a.isCompressed();
  const int* nnz = sys.a.innerNonZeroPtr();
  int bad = 0;
  for_range(lv.lines, threads_, par(lv), [&](Index L) {
    const Index base = L * lv.e0;
    std::array<Index, kMaxDims> xc{};
    for (int a = 1; a < n; ++a) xc[uz(a)] = lv.line_coord(L, a);
    int line_bad = 0;
    for (Index i = 0; i < lv.e0; ++i) {
      const Index c = base + i;
      d[c] = T(0);
      for (int a = 0; a < n; ++a) w[uz(a)][c] = T(0);
      const Index j = sys.unknown_of_cell[uz(c)];
      if (j < 0) continue;
      xc[0] = i;
      double diag = 0.0;
      const int pend = compressed ? outer[j + 1] : outer[j] + nnz[j];
      for (int q = outer[j]; q < pend; ++q) {
        const Index r = inner[q];
        const double v = val[q];
        if (r == j) {
          diag += v;
          continue;
        }
        if (v == 0.0) continue;
        const Index delta = sys.cell_of_unknown[uz(r)] - c;
        bool matched = false;
        for (int a = 0; a < n && !matched; ++a) {
          const Index ea = lv.e[uz(a)], sa = lv.s[uz(a)], xa = xc[uz(a)];
          const Index plus = xa + 1 < ea ? sa : (lv.per[uz(a)] ? -(ea - 1) * sa : kNoDelta);
          const Index minus = xa >= 1 ? -sa : (lv.per[uz(a)] ? (ea - 1) * sa : kNoDelta);
          if (delta == plus) {
            matched = true;
            if (v > 0.0) line_bad |= 2;
            const double wv = -v / (plus == minus ? 2.0 : 1.0);  // extent-2 periodic: two links
            w[uz(a)][c] = static_cast<T>(wv);
            if (static_cast<double>(w[uz(a)][c]) != wv) line_bad |= 4;
          } else if (delta == minus) {
            matched = true;  // stored at the neighbour, as its +1 link
          }
        }
        if (!matched) line_bad |= 1;
      }
      d[c] = static_cast<T>(diag);
      if (static_cast<double>(d[c]) != diag) line_bad |= 4;
    }
    if (line_bad) {
#pragma omp atomic update
      bad |= line_bad;
    }
  });
  return bad;
}

void Hierarchy::build(const LaplaceSystem& sys) {
  const GridShape& shape = sys.shape;
  const Index cells = shape.size();

  // Axes of extent 1 carry no links (their ring is in the clamp term); dropping them keeps the
  // linear cell index and gives long lines along axis 0.
  int n = 0;
  std::array<Index, kMaxDims> e{};
  std::array<bool, kMaxDims> per{};
  for (int a = 0; a < shape.dims(); ++a)
    if (shape.extent(a) > 1) {
      e[uz(n)] = shape.extent(a);
      per[uz(n)] = shape.periodic(a);
      ++n;
    }
  if (n == 0) {
    n = 1;
    e[0] = 1;
  }
  constexpr std::size_t kMaxLevels = 64;  // 2^n boxes: at most log2(2^34 cells) + 1 levels
  levels_.reserve(kMaxLevels);            // references to levels stay valid while levels are added
  if (levels_.empty()) levels_.emplace_back();
  nlevels_ = 1;
  Level& lv0 = levels_[0];
  lv0.unit = false;
  lv0.krylov = false;
  init_geometry(lv0, n, e, per);
  lv0.d.resize(uz(cells));
  lv0.w.resize(uz(n));
  std::array<float*, kMaxDims> wf{};
  for (int a = 0; a < n; ++a) {
    lv0.w[uz(a)].resize(uz(cells));
    wf[uz(a)] = lv0.w[uz(a)].data();
  }
  int bad = fill_fine<float>(sys, lv0, lv0.d.data(), wf);
  if (bad & 1) throw InputError("multigrid: the system matrix links cells that are not grid neighbours");
  if (bad & 2) throw InputError("multigrid: the system matrix has a positive off-diagonal entry");
  fine_exact_ = (bad & 4) == 0;
  fine_double_ = {};
  if (!fine_exact_) {  // the outer CG needs the exact operator
    fine_double_.d.resize(uz(cells));
    fine_double_.w.assign(uz(n), std::vector<double>(uz(cells)));
    std::array<double*, kMaxDims> wd{};
    for (int a = 0; a < n; ++a) wd[uz(a)] = fine_double_.w[uz(a)].data();
    fill_fine<double>(sys, lv0, fine_double_.d.data(), wd);
  }

  // Clamp term: the diagonal minus the incident links (ring, clamped and goal neighbours).
  std::vector<double>& clamp = clamp_;
  clamp.assign(uz(cells), 0.0);
  for_range(lv0.lines, threads_, par(lv0), [&](Index L) {
    const Index base = L * lv0.e0;
    auto wt = [&](int a, Index c) {
      return fine_exact_ ? double(lv0.w[uz(a)][uz(c)]) : fine_double_.w[uz(a)][uz(c)];
    };
    int line_bad = 0;
    for (Index i = 0; i < lv0.e0; ++i) {
      const Index c = base + i;
      if (sys.unknown_of_cell[uz(c)] < 0) continue;
      const double dc = fine_exact_ ? double(lv0.d[uz(c)]) : fine_double_.d[uz(c)];
      double links = 0.0;
      if (lv0.e0 > 1) links += wt(0, c) + (i > 0 ? wt(0, c - 1) : wt(0, base + lv0.e0 - 1));
      for (int a = 1; a < n; ++a) {
        const Index mb = lv0.line_minus[uz(L * (n - 1) + a - 1)];
        links += wt(a, c) + (mb == kNone ? 0.0 : wt(a, mb + i));
      }
      const double cl = dc - links;
      if (!(cl >= -1e-12 * dc) || !(dc > 0.0)) line_bad = 1;
      clamp[uz(c)] = std::max(cl, 0.0);
    }
    if (line_bad) {
#pragma omp atomic write
      bad = 8;
    }
  });
  if (bad == 8) throw InputError("multigrid: the system matrix is not a diagonally dominant grid Laplacian");
  make_unit(lv0);
  finish_level(lv0);

  // Coarsen by 2^n boxes until the dense coarsest solve is cheap.
  double ratio = 1.0;
  while (levels_[nlevels_ - 1].active > p_.coarsest_cells && nlevels_ < kMaxLevels) {
    Level& f = levels_[nlevels_ - 1];
    bool shrinks = false;
    for (int a = 0; a < n; ++a) shrinks = shrinks || f.e[uz(a)] > 1;
    if (!shrinks) break;
    // Boxes whose cells are not connected inside the box (corridors on both sides of a maze wall)
    // make a poor piecewise-constant coarse space: where they are common, the coarsening stops
    // and this level is solved directly.
    if (split_box_fraction(f) > p_.max_split_boxes) break;
    if (levels_.size() == nlevels_) levels_.emplace_back();
    Level& c = levels_[nlevels_];
    c.krylov = false;
    coarsen(f, clamp_, c, cclamp_);
    ratio *= static_cast<double>(f.cells) / static_cast<double>(c.cells);
    // K-cycle where the accumulated coarsening ratio reaches 4, so the cost stays O(N) (Notay &
    // Vassilevski 2008, §4): every level in 2-D and 3-D, every other level in 1-D.
    if (ratio >= 3.9) {
      c.krylov = true;
      ratio = 1.0;
    }
    finish_level(c);
    std::swap(clamp_, cclamp_);
    ++nlevels_;
  }
  build_coarsest(levels_[nlevels_ - 1]);
}

void Hierarchy::coarsen(Level& f, const std::vector<double>& fclamp, Level& c, std::vector<double>& cclamp) {
  const int n = f.n;
  std::array<Index, kMaxDims> e{};
  for (int a = 0; a < n; ++a) e[uz(a)] = (f.e[uz(a)] + 1) / 2;
  init_geometry(c, n, e, f.per);

  // Children of each coarse line, parents of each fine line.
  c.child_begin.assign(uz(c.lines + 1), 0);
  c.child_lines.clear();
  for (Index L = 0; L < c.lines; ++L) {
    c.child_begin[uz(L)] = static_cast<Index>(c.child_lines.size());
    const int m = n - 1;
    for (int combo = 0; combo < (1 << m); ++combo) {
      Index fl = 0;
      bool ok = true;
      for (int a = 1; a < n; ++a) {
        const Index xa = 2 * c.line_coord(L, a) + ((combo >> (a - 1)) & 1);
        if (xa >= f.e[uz(a)]) ok = false;
        fl += xa * (f.s[uz(a)] / f.e0);
      }
      if (ok) c.child_lines.push_back(fl);
    }
  }
  c.child_begin[uz(c.lines)] = static_cast<Index>(c.child_lines.size());
  f.parent_base.assign(uz(f.lines), 0);
  for (Index L = 0; L < c.lines; ++L)
    for (Index k = c.child_begin[uz(L)]; k < c.child_begin[uz(L + 1)]; ++k)
      f.parent_base[uz(c.child_lines[uz(k)])] = L * c.e0;

  cclamp.assign(uz(c.cells), 0.0);
  c.d.assign(uz(c.cells), 0.0f);
  c.w.assign(uz(n), Buffer<float>(uz(c.cells), 0.0f));
  std::vector<std::uint8_t>& act = act_;
  act.assign(uz(c.cells), 0);
  // Galerkin P^T A P with piecewise-constant P: a fine link between two boxes adds its weight to
  // the coarse link between them; a link inside a box cancels; clamp terms add up.
  for_range(c.lines, threads_, par(f), [&](Index L) {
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
        if (!(f.diag_at(fc) > 0.0f)) continue;
        act[uz(cc)] = 1;
        cclamp[uz(cc)] += fclamp[uz(fc)];
        const bool cross0 = i + 1 < f.e0 ? (i & 1) == 1 : (f.per[0] && i / 2 != 0);
        if (cross0) c.w[0][uz(cc)] += f.link_at(0, fc);
        for (int a = 1; a < n; ++a)
          if (cross[uz(a)]) c.w[uz(a)][uz(cc)] += f.link_at(a, fc);
      }
    }
  });
  for_range(c.lines, threads_, par(c), [&](Index L) {
    const Index base = L * c.e0;
    for (Index i = 0; i < c.e0; ++i) {
      const Index cc = base + i;
      if (!act[uz(cc)]) continue;
      double links = 0.0;
      if (c.e0 > 1)
        links += double(c.w[0][uz(cc)]) + (i > 0 ? c.w[0][uz(cc - 1)] : c.w[0][uz(base + c.e0 - 1)]);
      for (int a = 1; a < n; ++a) {
        const Index mb = c.line_minus[uz(L * (n - 1) + a - 1)];
        links += double(c.w[uz(a)][uz(cc)]) + (mb == kNone ? 0.0 : double(c.w[uz(a)][uz(mb + i)]));
      }
      c.d[uz(cc)] = static_cast<float>(cclamp[uz(cc)] + links);
    }
  });
}

// Switches the level to the two-byte form when every link weight is 0 or 1 and every diagonal an
// integer below 256 (always so for assemble_laplace: a link is one face, a diagonal a count).
void Hierarchy::make_unit(Level& lv) {
  const Index cells = lv.cells;
  int ok = 1;
  for_range(lv.lines, threads_, par(lv), [&](Index L) {
    const Index base = L * lv.e0;
    bool line_ok = true;
    for (Index c = base; c < base + lv.e0; ++c) {
      const float dc = lv.d[uz(c)];
      line_ok = line_ok && dc >= 0.0f && dc < 256.0f && dc == std::floor(dc);
      for (int a = 0; a < lv.n; ++a) {
        const float wc = lv.w[uz(a)][uz(c)];
        line_ok = line_ok && (wc == 0.0f || wc == 1.0f);
      }
    }
    if (!line_ok) {
#pragma omp atomic write
      ok = 0;
    }
  });
  if (!ok) return;
  lv.mask.resize(uz(cells));
  lv.deg.resize(uz(cells));
  for_range(lv.lines, threads_, par(lv), [&](Index L) {
    const Index base = L * lv.e0;
    for (Index c = base; c < base + lv.e0; ++c) {
      unsigned m = 0;
      for (int a = 0; a < lv.n; ++a) m |= (lv.w[uz(a)][uz(c)] == 1.0f ? 1u : 0u) << a;
      lv.mask[uz(c)] = static_cast<std::uint8_t>(m);
      lv.deg[uz(c)] = static_cast<std::uint8_t>(lv.d[uz(c)]);
    }
  });
  lv.inv_table.assign(256, 0.0f);
  for (int k = 1; k < 256; ++k) lv.inv_table[uz(k)] = static_cast<float>(1.0 / k);
  lv.unit = true;  // d and w keep their storage for the next solve
}

void Hierarchy::finish_level(Level& lv) {
  const Index cells = lv.cells;
  if (!lv.unit) lv.dinv.resize(uz(cells));
  Index active = 0;
  for (Index c = 0; c < cells; ++c) {
    const float dc = lv.diag_at(c);
    if (!lv.unit) lv.dinv[uz(c)] = dc > 0.0f ? static_cast<float>(1.0 / double(dc)) : 0.0f;
    if (dc > 0.0f) ++active;
  }
  lv.active = active;
  lv.x.resize(uz(cells));
  lv.b.resize(uz(cells));
  if (lv.krylov) {
    lv.v.resize(uz(cells));
    lv.rt.resize(uz(cells));
    lv.c2.resize(uz(cells));
    lv.wv.resize(uz(cells));
  }
}

double Hierarchy::split_box_fraction(const Level& f) const {
  const int n = f.n;
  std::array<Index, kMaxDims> ce{};
  Index clines = 1;
  for (int a = 0; a < n; ++a) {
    ce[uz(a)] = (f.e[uz(a)] + 1) / 2;
    if (a > 0) clines *= ce[uz(a)];
  }
  const int combos = 1 << (n - 1), nodes = 1 << n;
  const auto counts = sum_range<2>(clines, threads_, par(f), [&](Index L, double* acc) {
    std::array<Index, 128> fl{};  // fine line of each combination of the axes >= 1, or kNone
    Index rem = L;
    std::array<Index, kMaxDims> cx{};
    for (int a = 1; a < n; ++a) {
      cx[uz(a)] = rem % ce[uz(a)];
      rem /= ce[uz(a)];
    }
    for (int combo = 0; combo < combos; ++combo) {
      Index line = 0;
      for (int a = 1; a < n && line != kNone; ++a) {
        const Index xa = 2 * cx[uz(a)] + ((combo >> (a - 1)) & 1);
        line = xa < f.e[uz(a)] ? line + xa * (f.s[uz(a)] / f.e0) : kNone;
      }
      fl[uz(combo)] = line;
    }
    double boxes = 0.0, split = 0.0;
    std::array<int, 256> parent{};
    std::array<Index, 256> cell{};
    auto root = [&](int k) {
      while (parent[uz(k)] != k) k = parent[uz(k)] = parent[uz(parent[uz(k)])];
      return k;
    };
    for (Index bx = 0; bx < ce[0]; ++bx) {
      int active = 0;
      for (int k = 0; k < nodes; ++k) {
        const Index x0 = 2 * bx + (k & 1), line = fl[uz(k >> 1)];
        cell[uz(k)] =
            (line != kNone && x0 < f.e0 && f.diag_at(line * f.e0 + x0) > 0.0f) ? line * f.e0 + x0 : kNone;
        parent[uz(k)] = k;
        if (cell[uz(k)] != kNone) ++active;
      }
      if (active == 0) continue;
      boxes += 1.0;
      for (int k = 0; k < nodes; ++k) {
        if (cell[uz(k)] == kNone) continue;
        for (int a = 0; a < n; ++a) {
          const int bit = 1 << a, k2 = k | bit;
          if ((k & bit) || cell[uz(k2)] == kNone) continue;
          const bool wrap2 = f.per[uz(a)] && f.e[uz(a)] == 2;  // the wrap link joins the same pair
          if (f.link_at(a, cell[uz(k)]) > 0.0f || (wrap2 && f.link_at(a, cell[uz(k2)]) > 0.0f))
            parent[uz(root(k))] = root(k2);
        }
      }
      int roots = 0;
      for (int k = 0; k < nodes; ++k)
        if (cell[uz(k)] != kNone && root(k) == k) ++roots;
      if (roots > 1) split += 1.0;
    }
    acc[0] += boxes;
    acc[1] += split;
  });
  return counts[0] > 0.0 ? counts[1] / counts[0] : 0.0;
}

void Hierarchy::build_coarsest(const Level& lv) {
  coarse_cells_.clear();
  std::vector<Index> index(uz(lv.cells), -1);
  for (Index c = 0; c < lv.cells; ++c)
    if (lv.diag_at(c) > 0.0f) {
      index[uz(c)] = static_cast<Index>(coarse_cells_.size());
      coarse_cells_.push_back(c);
    }
  const auto m = static_cast<Eigen::Index>(coarse_cells_.size());
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(uz(m * (2 * lv.n + 1)));
  for (Eigen::Index k = 0; k < m; ++k) {
    const Index c = coarse_cells_[uz(k)];
    entries.emplace_back(k, k, lv.diag_at(c));
    const Index line = c / lv.e0, i = c % lv.e0;
    for (int ax = 0; ax < lv.n; ++ax) {
      Index nb = kNone;
      if (ax == 0) {
        if (lv.e0 > 1) nb = i + 1 < lv.e0 ? c + 1 : (lv.per[0] ? c - (lv.e0 - 1) : kNone);
      } else {
        const Index pl = lv.line_plus[uz(line * (lv.n - 1) + ax - 1)];
        nb = pl == kNone ? kNone : pl + i;
      }
      const double wgt = lv.link_at(ax, c);
      if (nb == kNone || wgt == 0.0 || index[uz(nb)] < 0) continue;
      entries.emplace_back(k, index[uz(nb)], -wgt);
      entries.emplace_back(index[uz(nb)], k, -wgt);
    }
  }
  Eigen::SparseMatrix<double> a(m, m);
  a.setFromTriplets(entries.begin(), entries.end());  // sums duplicates (periodic extent 2)
  coarse_dense_ = m <= 512;
  bool ok = true;
  if (coarse_dense_) {
    coarse_llt_.compute(Eigen::MatrixXd(a));
    ok = coarse_llt_.info() == Eigen::Success;
  } else {
    coarse_ldlt_.compute(a);
    ok = coarse_ldlt_.info() == Eigen::Success && (coarse_ldlt_.vectorD().array() > 0.0).all();
  }
  if (!ok)
    throw InputError(
        "multigrid: the coarsest Galerkin matrix is not positive definite (the system is singular)");
  coarse_rhs_.resize(m);
}

void Hierarchy::coarse_solve(const float* b, float* x) {
  const Level& lv = levels_[nlevels_ - 1];
  std::fill(x, x + lv.cells, 0.0f);
  const auto m = static_cast<Eigen::Index>(coarse_cells_.size());
  for (Eigen::Index k = 0; k < m; ++k) coarse_rhs_[k] = b[coarse_cells_[uz(k)]];
  if (coarse_dense_)
    coarse_llt_.solveInPlace(coarse_rhs_);
  else
    coarse_rhs_ = coarse_ldlt_.solve(coarse_rhs_);
  for (Eigen::Index k = 0; k < m; ++k) x[coarse_cells_[uz(k)]] = static_cast<float>(coarse_rhs_[k]);
}

void Hierarchy::smooth(int l, const float* b, float* x, bool forward, bool zero_guess) {
  const Level& lv = levels_[uz(l)];
  with_stencil(lv, [&](const auto& st) {
    if (forward) {
      gs_colour(lv, st, threads_, b, x, 0, zero_guess);
      gs_colour(lv, st, threads_, b, x, 1, false);
      gs_sequential(lv, st, b, x, true);
    } else {
      gs_sequential(lv, st, b, x, false);
      gs_colour(lv, st, threads_, b, x, 1, false);
      gs_colour(lv, st, threads_, b, x, 0, false);
    }
  });
}

void Hierarchy::residual_restrict(int l, const float* b, const float* x) {
  const Level& f = levels_[uz(l)];
  Level& c = levels_[uz(l + 1)];
  float* cb = c.b.data();
  with_stencil(f, [&](const auto& st) {
    for_range(c.lines, threads_, par(f), [&](Index L) {
      const Index cbase = L * c.e0;
      std::fill(cb + cbase, cb + cbase + c.e0, 0.0f);
      float* tmp = scratch<float>(f.e0);
      for (Index k = c.child_begin[uz(L)]; k < c.child_begin[uz(L + 1)]; ++k) {
        const Index fl = c.child_lines[uz(k)];
        const Index fbase = fl * f.e0;
        offaxis_sum<float>(f, st, fl, x, tmp);
        add_axis0<float>(st, f.e0, fbase, x + fbase, tmp);
        for (Index i = 0; i < f.e0; ++i)
          cb[cbase + i / 2] += b[fbase + i] - st.diag(fbase + i) * x[fbase + i] + tmp[i];
      }
    });
  });
}

void Hierarchy::prolong_add(int l, float* x) {
  const Level& f = levels_[uz(l)];
  const Level& c = levels_[uz(l + 1)];
  const float* xc = c.x.data();
  // Inactive cells may pick up values here; every link and diagonal entry of theirs is zero.
  for_range(f.lines, threads_, par(f), [&](Index L) {
    const Index base = L * f.e0, pbase = f.parent_base[uz(L)];
    for (Index i = 0; i < f.e0; ++i) x[base + i] += xc[pbase + i / 2];
  });
}

void Hierarchy::cycle(int l, const float* b, float* x) {
  if (l == levels() - 1) {
    coarse_solve(b, x);
    return;
  }
  for (int s = 0; s < p_.pre_smooth; ++s) smooth(l, b, x, true, s == 0);
  if (p_.pre_smooth == 0) std::fill(x, x + levels_[uz(l)].cells, 0.0f);
  residual_restrict(l, b, x);
  Level& c = levels_[uz(l + 1)];
  if (c.krylov && l + 1 < levels() - 1)
    kcycle(l + 1);
  else
    cycle(l + 1, c.b.data(), c.x.data());
  prolong_add(l, x);
  for (int s = 0; s < p_.post_smooth; ++s) smooth(l, b, x, false, false);
}

// K-cycle (Notay & Vassilevski 2008, Algorithm 2.1 with two inner FCG steps): on level l, solve
// A_l x = b approximately by flexible CG preconditioned with the cycle of level l.
void Hierarchy::kcycle(int l) {
  Level& lv = levels_[uz(l)];
  const WeightStencil st = weights_of(lv);  // never the fine level
  const bool pl = par(lv);
  float* x = lv.x.data();
  float* b = lv.b.data();
  float* v = lv.v.data();
  cycle(l, b, x);  // c1
  auto s1 = sum_range<2>(lv.lines, threads_, pl, [&](Index L, double* acc) {
    acc[0] += apply_line<float>(lv, st, L, x, v);  // rho1 = c1.A c1
    const Index base = L * lv.e0;
    double xb = 0.0;
    for (Index i = 0; i < lv.e0; ++i) xb += double(x[base + i]) * double(b[base + i]);  // alpha1
    acc[1] += xb;
  });
  const double rho1 = s1[0], alpha1 = s1[1];
  if (!(rho1 > 0.0)) return;
  const auto a1 = static_cast<float>(alpha1 / rho1);
  float* rt = lv.rt.data();
  auto s2 = sum_blocks<2>(lv.cells, threads_, pl, [&](Index k0, Index k1) {
    double rr = 0.0, bb = 0.0;
    for (Index i = k0; i < k1; ++i) {
      rt[i] = b[i] - a1 * v[i];
      rr += double(rt[i]) * double(rt[i]);
      bb += double(b[i]) * double(b[i]);
    }
    return std::array<double, 2>{rr, bb};
  });
  if (s2[0] <= p_.kcycle_threshold * p_.kcycle_threshold * s2[1]) {
    for_range(lv.cells, threads_, pl, [&](Index i) { x[i] *= a1; });
    return;
  }
  float* c2 = lv.c2.data();
  float* wv = lv.wv.data();
  cycle(l, rt, c2);
  auto s3 = sum_range<3>(lv.lines, threads_, pl, [&](Index L, double* acc) {
    acc[1] += apply_line<float>(lv, st, L, c2, wv);  // beta = c2.A c2
    const Index base = L * lv.e0;
    double cv = 0.0, cr = 0.0;
    for (Index i = 0; i < lv.e0; ++i) {
      cv += double(c2[base + i]) * double(v[base + i]);   // gamma
      cr += double(c2[base + i]) * double(rt[base + i]);  // alpha2
    }
    acc[0] += cv;
    acc[2] += cr;
  });
  const double gamma = s3[0], beta = s3[1], alpha2 = s3[2];
  const double rho2 = beta - gamma * gamma / rho1;
  if (!(rho2 > 0.0)) {
    for_range(lv.cells, threads_, pl, [&](Index i) { x[i] *= a1; });
    return;
  }
  const auto f1 = static_cast<float>(alpha1 / rho1 - gamma * alpha2 / (rho1 * rho2));
  const auto f2 = static_cast<float>(alpha2 / rho2);
  for_range(lv.cells, threads_, pl, [&](Index i) { x[i] = f1 * x[i] + f2 * c2[i]; });
}

/// Threads for `threads = 0`: OpenMP's default, but one thread for grids below kAutoParallelCells
/// (the gain is small there) and on an oversubscribed machine (1-minute load average above twice
/// the processor count): every kernel ends in a barrier, and a barrier waits for a time slice of
/// each thread, which made two threads ten times slower than one in such conditions.
int default_threads(Index cells) {
  constexpr Index kAutoParallelCells = 262144;
  const int max_threads = omp_get_max_threads();
  if (max_threads <= 1 || cells < kAutoParallelCells) return 1;
  double load[1] = {0.0};
  if (getloadavg(load, 1) == 1 && load[0] > 2.0 * omp_get_num_procs()) return 1;
  return max_threads;
}

}  // namespace

/// The hierarchy and the outer vectors, kept between solves.
struct MultigridWorkspace {
  explicit MultigridWorkspace(const MultigridParams& params) : hierarchy(params, 1) {}
  Hierarchy hierarchy;
  Buffer<double> xs, bs;
  Buffer<float> p, q;
};

MultigridSolver::~MultigridSolver() = default;

MultigridSolver::MultigridSolver(const MultigridParams& params) : params_(params) {
  if (!(params_.tol > 0.0) || !std::isfinite(params_.tol))
    throw InputError("--tol: must be a positive number, got " + std::to_string(params_.tol));
  if (params_.max_iter < 0) throw InputError("--max-iter: must be >= 0");
  if (params_.threads < 0) throw InputError("threads: must be >= 0");
  if (params_.pre_smooth < 0 || params_.post_smooth < 0 || params_.pre_smooth + params_.post_smooth == 0)
    throw InputError("multigrid: needs at least one smoothing sweep");
  if (params_.coarsest_cells < 1) throw InputError("multigrid: coarsest_cells must be >= 1");
  if (params_.stagnation_window < 1) throw InputError("multigrid: stagnation_window must be >= 1");
}

SolveReport MultigridSolver::solve(const LaplaceSystem& system, Eigen::VectorXd& u) {
  const auto t0 = Clock::now();
  SolveReport rep;
  rep.method = "mg";
  const Index m = system.unknowns();
  if (static_cast<Index>(system.unknown_of_cell.size()) != system.shape.size() || system.a.rows() != m ||
      system.a.cols() != m || system.b.size() != m)
    throw InputError("multigrid: the Laplace system's sizes do not match its grid " +
                     system.shape.to_string());
  if (u.size() != m) u = Eigen::VectorXd::Zero(m);
  auto finish = [&](SolveStatus status, std::string reason) {
    rep.status = status;
    rep.reason = std::move(reason);
    rep.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    return rep;
  };
  last_levels_ = 0;
  last_setup_s_ = 0.0;
  const double bnorm = system.b.norm();
  if (m == 0) return finish(SolveStatus::Converged, "no unknowns");
  if (bnorm == 0.0) {  // A is nonsingular: the solution is 0
    u.setZero();
    return finish(SolveStatus::Converged, "zero right-hand side");
  }
  const int threads = params_.threads > 0 ? params_.threads : default_threads(system.shape.size());
  if (!work_) work_ = std::make_unique<MultigridWorkspace>(params_);
  Hierarchy& h = work_->hierarchy;
  h.set_threads(threads);
  h.build(system);
  last_levels_ = h.levels();
  last_setup_s_ = std::chrono::duration<double>(Clock::now() - t0).count();

  Level& f = h.fine();
  const Index cells = f.cells;
  const bool pf = cells >= kParallelCells;
  DoubleView exact_op{};
  if (!h.fine_weights_exact()) {
    exact_op.d = h.fine_double().d.data();
    for (int a = 0; a < f.n; ++a) exact_op.w[uz(a)] = h.fine_double().w[uz(a)].data();
  }
  // Outer FCG: the solution and the true residual in double precision, the Krylov vectors in
  // single precision (half the memory traffic). The recursive residual is replaced by the true one
  // whenever it has fallen by kReplace since the last replacement, and before convergence is
  // declared (the "reliable update" of van der Vorst & Ye, SIAM J. Sci. Comput. 22 (2000) 1635).
  constexpr double kReplace = 1e-3;
  Buffer<double>& xs = work_->xs;
  Buffer<double>& bs = work_->bs;
  Buffer<float>& p = work_->p;
  Buffer<float>& q = work_->q;
  xs.assign(uz(cells), 0.0);
  bs.assign(uz(cells), 0.0);
  p.resize(uz(cells));
  q.resize(uz(cells));
  for (Index j = 0; j < m; ++j) {
    const Index c = system.cell_of_unknown[uz(j)];
    xs[uz(c)] = u[j];
    bs[uz(c)] = system.b[j];
  }
  double* xp = xs.data();
  const double* bp = bs.data();
  float* pp = p.data();
  float* qp = q.data();
  float* rf = f.b.data();  // the residual: the right-hand side of the cycle
  float* zf = f.x.data();  // the preconditioned residual
  // rf = b - A x with the exact operator in double; returns ||b - A x||^2.
  auto true_residual = [&]() {
    auto run = [&](const auto& st) {
      return sum_range<1>(f.lines, threads, pf, [&](Index L, double* acc) {
        const Index base = L * f.e0;
        double* tmp = scratch<double>(f.e0);
        offaxis_sum<double>(f, st, L, xp, tmp);
        add_axis0<double>(st, f.e0, base, xp + base, tmp);
        double rr = 0.0;
        for (Index i = 0; i < f.e0; ++i) {
          const double ri = bp[base + i] - (double(st.diag(base + i)) * xp[base + i] - tmp[i]);
          rf[base + i] = static_cast<float>(ri);
          rr += ri * ri;
        }
        acc[0] += rr;
      })[0];
    };
    if (!h.fine_weights_exact()) return run(exact_op);
    return with_stencil(f, run);
  };
  // y = A x in single precision; returns x.y.
  auto apply = [&](const float* x, float* y) {
    return with_stencil(f, [&](const auto& st) {
      return sum_range<1>(f.lines, threads, pf,
                          [&](Index L, double* acc) { acc[0] += apply_line<float>(f, st, L, x, y); })[0];
    });
  };
  auto write_back = [&]() {
    for (Index j = 0; j < m; ++j) u[j] = xs[uz(system.cell_of_unknown[uz(j)])];
  };

  double rel = std::sqrt(true_residual()) / bnorm;
  rep.residual = rel;
  if (!std::isfinite(rel)) return finish(SolveStatus::NumericalFailure, "the warm start is not finite");
  if (rel <= params_.tol) return finish(SolveStatus::Converged, "the warm start already meets the tolerance");

  double best = rel, rel_replaced = rel;
  long best_it = 0;
  double pq_prev = 1.0;
  for (long it = 1; it <= params_.max_iter; ++it) {
    rep.iterations = it;
    h.cycle(0, rf, zf);  // z = M r
    bool fcg = it > 1;
    double pr = 0.0, pq = 0.0;
    for (;;) {
      double beta = 0.0;
      if (fcg) {
        // FCG(1): p = z - (z.A p_old / p_old.A p_old) p_old (Notay 2000, eq. (2.4), m_max = 1).
        const double zq = sum_blocks<1>(cells, threads, pf, [&](Index k0, Index k1) {
          double acc = 0.0;
          for (Index i = k0; i < k1; ++i) acc += double(zf[i]) * double(qp[i]);
          return std::array<double, 1>{acc};
        })[0];
        beta = -zq / pq_prev;
      }
      const auto betaf = static_cast<float>(beta);
      const auto dir = sum_blocks<3>(cells, threads, pf, [&](Index k0, Index k1) {
        double pr_acc = 0.0, pp_acc = 0.0, zz_acc = 0.0;
        for (Index i = k0; i < k1; ++i) {
          pp[i] = fcg ? zf[i] + betaf * pp[i] : zf[i];  // p holds no value before the first iteration
          pr_acc += double(pp[i]) * double(rf[i]);
          pp_acc += double(pp[i]) * double(pp[i]);
          zz_acc += double(zf[i]) * double(zf[i]);
        }
        return std::array<double, 3>{pr_acc, pp_acc, zz_acc};
      });
      // Round-off can make the new direction collapse onto the old one (in a one-dimensional
      // space it always does): then restart the recurrence from p = z.
      if (fcg && !(dir[1] > 1e-12 * dir[2])) {
        fcg = false;
        continue;
      }
      pr = dir[0];
      pq = apply(pp, qp);
      if (fcg && !(pq > 0.0)) {
        fcg = false;
        continue;
      }
      break;
    }
    if (!std::isfinite(pq) || !std::isfinite(pr)) {
      write_back();
      return finish(SolveStatus::NumericalFailure,
                    "a non-finite value appeared in iteration " + std::to_string(it));
    }
    if (!(pq > 0.0)) {
      write_back();
      rep.residual = std::sqrt(true_residual()) / bnorm;
      return finish(SolveStatus::NumericalFailure,
                    "CG breakdown (p.Ap <= 0) in iteration " + std::to_string(it));
    }
    const double alpha = pr / pq;
    const auto alphaf = static_cast<float>(alpha);
    pq_prev = pq;
    const double rr = sum_blocks<1>(cells, threads, pf, [&](Index k0, Index k1) {
      double acc = 0.0;
      for (Index i = k0; i < k1; ++i) {
        xp[i] += alpha * double(pp[i]);
        rf[i] -= alphaf * qp[i];
        acc += double(rf[i]) * double(rf[i]);
      }
      return std::array<double, 1>{acc};
    })[0];
    rel = std::sqrt(rr) / bnorm;
    if (rel <= params_.tol || rel <= kReplace * rel_replaced) {
      rel = std::sqrt(true_residual()) / bnorm;
      rel_replaced = rel;
      if (rel <= params_.tol) {
        write_back();
        rep.residual = rel;
        return finish(SolveStatus::Converged, "converged in " + std::to_string(it) + " iterations");
      }
    }
    if (!std::isfinite(rel)) {
      write_back();
      return finish(SolveStatus::NumericalFailure,
                    "a non-finite value appeared in iteration " + std::to_string(it));
    }
    if (rel < 0.99 * best) {
      best = rel;
      best_it = it;
    } else if (it - best_it >= params_.stagnation_window) {
      rel = std::sqrt(true_residual()) / bnorm;
      write_back();
      rep.residual = rel;
      return finish(SolveStatus::Stagnated, "the residual stalled at " + std::to_string(rel) + " after " +
                                                std::to_string(it) + " iterations (no 1% gain in " +
                                                std::to_string(params_.stagnation_window) + ")");
    }
  }
  rel = std::sqrt(true_residual()) / bnorm;
  write_back();
  rep.residual = rel;
  if (rel <= params_.tol) return finish(SolveStatus::Converged, "converged at the iteration limit");
  return finish(SolveStatus::MaxIterations, "not converged after " + std::to_string(params_.max_iter) +
                                                " iterations (relative residual " + std::to_string(rel) +
                                                ")");
}

std::unique_ptr<Solver> make_multigrid_solver(const SolverParams& params) {
  MultigridParams mg;
  mg.tol = params.tol;
  if (params.max_iter < 0) throw InputError("--max-iter: must be >= 0");
  if (params.max_iter > 0) mg.max_iter = params.max_iter;
  mg.threads = params.threads;
  return std::make_unique<MultigridSolver>(mg);
}

}  // namespace hfgrid
