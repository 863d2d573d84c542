// The harmonic field u = 1 - phi of one boundary condition, in wide-exponent form.
#pragma once

#include <vector>

#include "hfgrid/core/grid.h"
#include "hfgrid/planner/wide.h"
#include "hfgrid/planner/wide_cholesky.h"

namespace hfgrid {

/// u = 1 - phi over every cell of a grid: 1 on goals, 0 on obstacles, sources and free cells that
/// carry no flow, the solution of A u = b (laplace_system.h) elsewhere.
struct WideField {
  GridShape shape;
  std::vector<Wide> u;

  /// log(1 - phi) per cell (-inf where u = 0): the `--out-log` form.
  std::vector<double> log_values() const;
  /// phi = 1 - u per cell in double (exactly 1 where u < 2^-53: double cannot say more).
  std::vector<double> phi_values() const;
};

/// Width, in cells of goal distance, of the elimination bands of WideCholesky (see
/// wide_cholesky.h) on an n-D grid: the smallest factor entry on a dominant path is at least
/// (1/2n)^width, so width = floor(600 / ln(2n)) keeps it above e^-600 ~ 1e-261, inside the
/// double range (2^-1022 ~ 1e-308): 432 cells in 2-D, 334 in 3-D.
Index elimination_band_cells(int dims);

/// Shortest 2n-neighbour step count from each cell to a goal through non-blocked cells (periodic
/// axes wrap); -1 where no goal is reachable.
std::vector<Index> goal_distance(const Grid& grid);

/// Solves the Laplace problem of `grid` (goals placed, obstacles of their own kinds) with the
/// wide-exponent Cholesky path. `stats`, when given, receives the factorisation figures.
/// `band_cells` 0 picks elimination_band_cells(grid.dims()).
WideField solve_wide(const Grid& grid, WideFactorStats* stats = nullptr, Index band_cells = 0);

/// The Dirichlet and the Neumann field of one map (its obstacles made Dirichlet, then Neumann),
/// as solve_wide() computes each, with one ordering and one symbolic factorisation: the two
/// systems have the same unknowns (the Neumann system's no-flow components are carried as
/// decoupled rows with u = 0) and the same pattern, and differ only in values. The two numeric
/// factorisations and wide solves run on two threads.
struct WideFieldPair {
  WideField dirichlet, neumann;
  WideFactorStats dirichlet_stats, neumann_stats;
};
WideFieldPair solve_wide_pair(const Grid& grid, Index band_cells = 0);

}  // namespace hfgrid
