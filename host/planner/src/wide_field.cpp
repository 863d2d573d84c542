#include "hfgrid/planner/wide_field.h"

#include <chrono>
#include <cmath>
#include <exception>
#include <future>
#include <limits>

#include "hfgrid/core/error.h"
#include "hfgrid/core/grid_algorithms.h"
#include "hfgrid/core/laplace_system.h"
#include "hfgrid/core/spread_async.h"

namespace hfgrid {

std::vector<double> WideField::log_values() const {
  std::vector<double> out(u.size());
  for (std::size_t i = 0; i < u.size(); ++i) out[i] = u[i].log();
  return out;
}

std::vector<double> WideField::phi_values() const {
  std::vector<double> out(u.size());
  for (std::size_t i = 0; i < u.size(); ++i) out[i] = 1.0 - u[i].to_double();
  return out;
}

std::vector<Index> goal_distance(const Grid& grid) {
  return distances_from(grid.shape(), cells_of_kind(grid, CellKind::Goal),
                        [&grid](Index c) { return !is_blocked(grid[c]); });
}

Index elimination_band_cells(int dims) {
  return static_cast<Index>(std::floor(600.0 / std::log(2.0 * dims)));
}

namespace {

std::vector<int> elimination_bands(const Grid& grid, const LaplaceSystem& sys, Index band_cells) {
  if (band_cells <= 0) band_cells = elimination_band_cells(grid.dims());
  const std::vector<Index> dist = goal_distance(grid);
  std::vector<int> band(static_cast<std::size_t>(sys.unknowns()), 0);
  for (Index i = 0; i < sys.unknowns(); ++i) {
    const Index d = dist[static_cast<std::size_t>(sys.cell_of_unknown[static_cast<std::size_t>(i)])];
    band[static_cast<std::size_t>(i)] =
        d < 0 ? 0 : static_cast<int>(d / band_cells);  // no goal: u = 0, any band
  }
  return band;
}

WideField scatter_wide(const Grid& grid, const LaplaceSystem& sys, const std::vector<Wide>& x) {
  WideField f{grid.shape(), std::vector<Wide>(static_cast<std::size_t>(grid.size()))};
  for (Index c = 0; c < grid.size(); ++c) {
    if (grid[c] == CellKind::Goal) f.u[static_cast<std::size_t>(c)] = Wide{1.0, 0};
    const Index i = sys.unknown_of_cell[static_cast<std::size_t>(c)];
    if (i >= 0) f.u[static_cast<std::size_t>(c)] = x[static_cast<std::size_t>(i)];
  }
  return f;
}

}  // namespace

WideField solve_wide(const Grid& grid, WideFactorStats* stats, Index band_cells) {
  const LaplaceSystem sys = assemble_laplace(grid);
  const std::vector<int> band = elimination_bands(grid, sys, band_cells);
  WideCholesky chol;
  chol.factor(sys.a, band);
  WideField f = scatter_wide(grid, sys, chol.solve(sys.b));
  if (stats != nullptr) *stats = chol.stats();
  return f;
}

WideFieldPair solve_wide_pair(const Grid& grid, Index band_cells) {
  Grid gd = grid;
  gd.set_obstacle_kind(CellKind::DirichletObstacle);
  Grid gn = grid;
  gn.set_obstacle_kind(CellKind::NeumannObstacle);
  // the Neumann system is assembled on a second thread while this one assembles, orders and
  // analyses the Dirichlet system
  auto neumann_system = spread_async([&gn] { return assemble_laplace(gn); });
  const LaplaceSystem sd = assemble_laplace(gd);
  const std::vector<int> band = elimination_bands(gd, sd, band_cells);  // the same for both fields
  WideCholesky chol_d;
  std::exception_ptr analyze_failure;
  try {
    chol_d.analyze(sd.a, band);
  } catch (...) {
    analyze_failure = std::current_exception();
  }
  const LaplaceSystem sn = neumann_system.get();
  if (analyze_failure) std::rethrow_exception(analyze_failure);
  WideFieldPair out;
  // The Neumann system on the Dirichlet system's unknowns and pattern: its unknowns are those
  // of the Dirichlet system less the no-flow components (their cells touch no clamp), which
  // become decoupled rows 1 * u = 0. Should a map break that inclusion, solve them apart.
  bool subset = true;
  for (Index i = 0; i < sn.unknowns() && subset; ++i)
    subset =
        sd.unknown_of_cell[static_cast<std::size_t>(sn.cell_of_unknown[static_cast<std::size_t>(i)])] >= 0;
  if (!subset) {
    out.dirichlet = solve_wide(gd, &out.dirichlet_stats, band_cells);
    out.neumann = solve_wide(gn, &out.neumann_stats, band_cells);
    return out;
  }
  SparseMatrix an = sd.a;  // the Dirichlet pattern, Neumann values below
  an.makeCompressed();
  Eigen::VectorXd bn = Eigen::VectorXd::Zero(sd.unknowns());
  for (Index j = 0; j < an.outerSize(); ++j) {
    const Index cj = sd.cell_of_unknown[static_cast<std::size_t>(j)];
    const Index nj = sn.unknown_of_cell[static_cast<std::size_t>(cj)];
    if (nj >= 0) bn[j] = sn.b[nj];
    for (SparseMatrix::InnerIterator it(an, j); it; ++it) {
      const Index ni = sn.unknown_of_cell[static_cast<std::size_t>(
          sd.cell_of_unknown[static_cast<std::size_t>(it.row())])];
      if (nj >= 0 && ni >= 0)
        it.valueRef() = sn.a.coeff(static_cast<int>(ni), static_cast<int>(nj));
      else
        it.valueRef() = it.row() == j ? 1.0 : 0.0;
    }
  }
  WideCholesky chol_n = chol_d.copy_symbolic();
  std::vector<Wide> xn;
  // the Neumann factor on a second thread (the future's destructor waits for it should the
  // Dirichlet one throw)
  auto worker = spread_async([&] {
    chol_n.factorize(an);
    xn = chol_n.solve(bn);
  });
  chol_d.factorize(sd.a);
  std::vector<Wide> xd = chol_d.solve(sd.b);
  worker.get();  // rethrows the Neumann factor's failure
  out.dirichlet = scatter_wide(gd, sd, xd);
  out.neumann = scatter_wide(gd, sd, xn);
  // cells of the no-flow components: u = 0 as solve_wide() leaves them (they are not unknowns)
  out.dirichlet_stats = chol_d.stats();
  out.neumann_stats = chol_n.stats();
  return out;
}
}  // namespace hfgrid
