// The line structure and the coarsest solve shared by the core's multigrid and the emulator's
// W-cycle (see multigrid_parts.h).
#include "hfgrid/core/multigrid_parts.h"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <string>

#include "hfgrid/core/error.h"
#include "hfgrid/core/grid_lines.h"
#include "hfgrid/core/suitesparse_library.h"

namespace hfgrid::multigrid {

void LevelLines::init(int dims, const std::array<Index, kMaxDims>& extents,
                      const std::array<bool, kMaxDims>& periodic, SeamOrder order) {
  GridLines g = GridLines::make(dims, extents, periodic);
  n = dims;
  e = extents;
  per = periodic;
  s = g.s;
  cells = g.cells;
  e0 = g.e0;
  lines = g.lines;
  line_plus = std::move(g.plus);
  line_minus = std::move(g.minus);
  line_colour.assign(uz(lines), 0);
  seq_lines.clear();
  // the wrap of an odd periodic axis (x included) joins cells of one colour
  const bool whole =
      order == SeamOrder::WholeLevel && (g.any_odd_seam || (per[0] && e[0] > 2 && e[0] % 2 == 1));
  for (Index L = 0; L < lines; ++L) {
    // colour 2: a line relaxed sequentially after both colours
    const bool ordered = whole || g.odd_seam[uz(L)];
    line_colour[uz(L)] = ordered ? 2 : g.parity[uz(L)];
    if (ordered) seq_lines.push_back(L);
  }
}

void coarsen_lines(LevelLines& f, LevelLines& c, SeamOrder order) {
  const int n = f.n;
  std::array<Index, kMaxDims> e{};
  for (int a = 0; a < n; ++a) e[uz(a)] = (f.e[uz(a)] + 1) / 2;
  c.init(n, e, f.per, order);

  // Children of each coarse line (ascending: the combination's bits weigh the growing strides),
  // parents of each fine line.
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
}

// The sparse coarsest level is solved once or twice in every cycle (twice under a K-cycle level),
// tens of times per multigrid solve, and factored once per solve. CHOLMOD's simplicial LDL' does
// both faster than Eigen's SimplicialLDLT (one thread, the build VM; docs/performance.md,
// "Seventh pass"): on the 64 x 64 grid Laplacian (4 096 cells, 67-70 k entries in L with AMD
// either way) it factors in 2.3 ms against 3.8 and solves in 53 us against 137 (its triangular
// solves take several columns at a time); on the 512^2 levels where 1024^2 mazes stop
// coarsening (n = 262 144) it factors in 27-68 ms against 55-163 and solves in 2.4-3.2 ms against
// 2.5-10.5. Supernodal CHOLMOD is slower at these sizes (64 x 64: factor 12 ms, solve 174 us).
struct CoarsestSolve::SparseFactor {
  suitesparse::Session<int> chol;
  cholmod_dense* x = nullptr;  // cholmod_solve2's result and workspace, kept from one
  cholmod_dense* y = nullptr;  // solve to the next (it reallocates them only when the
  cholmod_dense* e = nullptr;  // size changes)

  SparseFactor() {
    cholmod_common& c = chol.common;
    c.supernodal = CHOLMOD_SIMPLICIAL;
    c.final_ll = 0;  // LDL': no square roots; D is checked for positive pivots
    c.nmethods = 1;  // AMD only (the default would also try METIS on large fill)
    c.method[0].ordering = CHOLMOD_AMD;
    c.postorder = 0;  // the etree postorder costs more in the analysis than it saves in the solves
  }
  ~SparseFactor() {
    chol.lib.free_dense(&x, &chol.common);
    chol.lib.free_dense(&y, &chol.common);
    chol.lib.free_dense(&e, &chol.common);
  }
  SparseFactor(const SparseFactor&) = delete;
  SparseFactor& operator=(const SparseFactor&) = delete;

  /// Factors `a` (both triangles stored; CHOLMOD reads the lower one); false if it is not
  /// positive definite. Throws Error when CHOLMOD fails otherwise (out of memory).
  bool factor(Eigen::SparseMatrix<double>& a) {
    chol.release_factor();
    cholmod_sparse av = suitesparse::symmetric_view(a);
    chol.factor = chol.lib.analyze_p(&av, nullptr, nullptr, 0, &chol.common);
    if (chol.factor == nullptr || chol.common.status < CHOLMOD_OK)
      throw Error("multigrid: CHOLMOD could not analyse the coarsest level (status " +
                  std::to_string(chol.common.status) + ")");
    chol.lib.factorize(&av, chol.factor, &chol.common);
    if (chol.common.status < CHOLMOD_OK)
      throw Error("multigrid: CHOLMOD could not factor the coarsest level (status " +
                  std::to_string(chol.common.status) + ")");
    const cholmod_factor& f = *chol.factor;
    if (chol.common.status == CHOLMOD_NOT_POSDEF || f.minor != f.n || f.is_ll || f.is_super) return false;
    // simplicial LDL': D(j) is the first entry of column j (CHOLMOD user guide, cholmod_factor)
    const auto* lp = static_cast<const int*>(f.p);
    const auto* lx = static_cast<const double*>(f.x);
    for (std::size_t j = 0; j < f.n; ++j)
      if (!(lx[lp[j]] > 0.0)) return false;
    return true;
  }

  /// rhs = A^{-1} rhs.
  void solve(Eigen::VectorXd& rhs) {
    cholmod_dense bv{};
    bv.nrow = bv.d = bv.nzmax = static_cast<std::size_t>(rhs.size());
    bv.ncol = 1;
    bv.x = rhs.data();
    bv.xtype = CHOLMOD_REAL;
    bv.dtype = CHOLMOD_DOUBLE;
    if (!chol.lib.solve2(CHOLMOD_A, chol.factor, &bv, nullptr, &x, nullptr, &y, &e, &chol.common))
      throw Error("multigrid: CHOLMOD's solve of the coarsest level failed (status " +
                  std::to_string(chol.common.status) + ")");
    const auto* xv = static_cast<const double*>(x->x);
    std::copy(xv, xv + rhs.size(), rhs.data());
  }
};

// A sparse coarsest level of up to kSmallSparse cells is factored by Eigen's SimplicialLDLT
// instead: a process that needs no other factorisation then never loads CHOLMOD, OpenBLAS, LAPACK
// and METIS (4-6 ms of a cold process and OpenBLAS's thread pool; suitesparse_library.h). The
// Neumann component of a 256^2 street map's wide field stops coarsening on levels of 800-3 500
// cells: by Eigen, a cold `hfgrid plan --bc neumann` took a median 22.5 ms against 29 ms on
// Milan_2_256 (813 and 967 cells) and 17 ms against 22.5 ms on Boston_2_256 (917), and fields in
// a warm process stayed within 5 % (docs/performance.md, "Eleventh pass"). Larger levels keep
// CHOLMOD, for the factorisation and solve times above.
constexpr Eigen::Index kSmallSparse = 2048;

struct CoarsestSolve::SmallFactor {
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt;
};

CoarsestSolve::CoarsestSolve() = default;
CoarsestSolve::~CoarsestSolve() = default;
CoarsestSolve::CoarsestSolve(CoarsestSolve&&) noexcept = default;
CoarsestSolve& CoarsestSolve::operator=(CoarsestSolve&&) noexcept = default;

bool CoarsestSolve::factor_entries(std::vector<Eigen::Triplet<double>>& entries) {
  const auto m = static_cast<Eigen::Index>(cells_.size());
  Eigen::SparseMatrix<double> a(m, m);
  a.setFromTriplets(entries.begin(), entries.end());  // sums duplicates (periodic extent 2)
  dense_ = m <= 512;
  rhs_.resize(m);
  if (dense_) {
    llt_.compute(Eigen::MatrixXd(a));
    return llt_.info() == Eigen::Success;
  }
  small_ = m <= kSmallSparse;
  if (small_) {
    if (!small_factor_) small_factor_ = std::make_unique<SmallFactor>();
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>>& f =
        small_factor_->ldlt;
    f.compute(a);
    return f.info() == Eigen::Success && (f.vectorD().array() > 0.0).all();
  }
  if (!sparse_) sparse_ = std::make_unique<SparseFactor>();
  return sparse_->factor(a);
}

void CoarsestSolve::solve(const float* b, float* x) {
  std::fill(x, x + level_cells_, 0.0f);
  const auto m = static_cast<Eigen::Index>(cells_.size());
  for (Eigen::Index k = 0; k < m; ++k) rhs_[k] = b[cells_[uz(k)]];
  if (dense_)
    llt_.solveInPlace(rhs_);
  else if (small_)
    rhs_ = small_factor_->ldlt.solve(rhs_);
  else
    sparse_->solve(rhs_);
  for (Eigen::Index k = 0; k < m; ++k) x[cells_[uz(k)]] = static_cast<float>(rhs_[k]);
}

}  // namespace hfgrid::multigrid
