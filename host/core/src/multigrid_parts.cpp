// The line structure and the coarsest solve shared by the core's multigrid and the emulator's
// W-cycle (see multigrid_parts.h).
#include "hfgrid/core/multigrid_parts.h"

#include "hfgrid/core/grid_lines.h"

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

bool CoarsestSolve::factor_entries(std::vector<Eigen::Triplet<double>>& entries) {
  const auto m = static_cast<Eigen::Index>(cells_.size());
  Eigen::SparseMatrix<double> a(m, m);
  a.setFromTriplets(entries.begin(), entries.end());  // sums duplicates (periodic extent 2)
  dense_ = m <= 512;
  bool ok = true;
  if (dense_) {
    llt_.compute(Eigen::MatrixXd(a));
    ok = llt_.info() == Eigen::Success;
  } else {
    ldlt_.compute(a);
    ok = ldlt_.info() == Eigen::Success && (ldlt_.vectorD().array() > 0.0).all();
  }
  rhs_.resize(m);
  return ok;
}

void CoarsestSolve::solve(const float* b, float* x) {
  std::fill(x, x + level_cells_, 0.0f);
  const auto m = static_cast<Eigen::Index>(cells_.size());
  for (Eigen::Index k = 0; k < m; ++k) rhs_[k] = b[cells_[uz(k)]];
  if (dense_)
    llt_.solveInPlace(rhs_);
  else
    rhs_ = ldlt_.solve(rhs_);
  for (Eigen::Index k = 0; k < m; ++k) x[cells_[uz(k)]] = static_cast<float>(rhs_[k]);
}

}  // namespace hfgrid::multigrid
