// Multigrid-preconditioned conjugate gradients for the free-cell Laplace system on a masked n-D
// grid: the O(N) class of method that Connolly & Grupen 1993 point to for large grids.
//
// Method (all levels matrix-free on the structured grid):
//  - Aggregation multigrid with 2^n cell boxes and piecewise-constant prolongation P. The Galerkin
//    coarse operator P^T A P of a weighted graph Laplacian plus a diagonal clamp term is again a
//    weighted 2n-point stencil plus a clamp term on the coarse structured grid (the weight of a
//    coarse link is the sum of the fine links crossing between the two boxes; the clamp terms add
//    up), so every level stores one diagonal and n link weights per cell; obstacle cells are
//    masked by zero weights.
//  - Each coarse level is solved by the K-cycle of Notay & Vassilevski, "Recursive Krylov-based
//    multigrid cycles", Numer. Linear Algebra Appl. 15 (2008) 473-487: two steps of flexible CG
//    preconditioned by the next level (one step when the residual already fell by t = 0.25), which
//    corrects the too-weak piecewise-constant coarse correction without tuned scaling factors.
//  - Smoother: red-black Gauss-Seidel (forward before, backward after the coarse correction, so the
//    preconditioner is symmetric but for an odd periodic x axis); cells on the last layer of an odd
//    periodic axis >= 1 form a third colour swept in order. The coarsest level (a few dozen cells)
//    is solved by dense Cholesky. The implementation is in src/multigrid/ and, for the parts the
//    emulator's W-cycle uses as well, in multigrid_parts.h.
//  - Boxes whose cells are connected only through the outside (the two sides of a maze wall) make a
//    poor coarse space; where more than MultigridParams::max_split_boxes of them would form, the
//    coarsening stops and that level is solved by sparse Cholesky (CHOLMOD's simplicial LDL',
//    loaded at the first such factorisation; multigrid_parts.h, CoarsestSolve). A
//    random 20% obstacle map has about 5% such boxes on the fine level (two diagonal free cells);
//    a serpentine maze of 1-wide corridors has nearly all of them on its second coarse level.
//  - The preconditioner and the Krylov vectors of the outer flexible CG (Notay, "Flexible conjugate
//    gradients", SIAM J. Sci. Comput. 22 (2000) 1444-1460, FCG(1)) are single precision; the
//    solution and the true residual are double. The recursive residual is replaced by the true one
//    whenever it has fallen by 1e-3 and before convergence is declared, so the reported relative
//    residual ||b - A u|| / ||b|| is that of the returned u, computed in double (1e-10 and below).
//  - The fine level of an assembled grid Laplacian (unit link weights between every two
//    neighbouring unknowns) reads no link weights: its kernels hold the other cells at zero, so a
//    cell's neighbour sum is a plain sum. The line kernels are written so that the compiler
//    vectorises them (a whole line's new values, then the colour's cells), both colours of a sweep
//    run in one pass over the lines, and dot products keep four partial sums.
//  - OpenMP over lines of the grid for the large levels.
#pragma once

#include <memory>
#include <vector>

#include "hfgrid/core/grid.h"
#include "hfgrid/core/solver.h"

namespace hfgrid {

/// Parameters of the multigrid solver (defaults tuned on 2-D and 3-D obstacle maps).
struct MultigridParams {
  double tol = 1e-10;   ///< stop at this relative residual ||b - A u|| / ||b||
  long max_iter = 500;  ///< outer FCG iterations
  /// OpenMP threads; 0 = the OpenMP default, except one thread below 2^18 cells and when the
  /// 1-minute load average exceeds twice the processor count (oversubscribed: barriers stall)
  int threads = 0;
  int pre_smooth = 1;         ///< red-black Gauss-Seidel sweeps before the coarse correction
  int post_smooth = 1;        ///< sweeps after it
  Index coarsest_cells = 64;  ///< stop coarsening at this many active cells (dense Cholesky)
  /// Stop coarsening (and solve that level by sparse Cholesky) when more than this fraction of the
  /// 2^n boxes would join cells that are not connected inside the box (maze walls).
  double max_split_boxes = 0.2;
  /// The same bound for systems with no-flux (Neumann) faces, on levels of at most
  /// noflux_direct_cells active cells: such walls leave a split box's cells uncoupled.
  double max_split_boxes_noflux = 0.05;
  Index noflux_direct_cells = 4096;
  double kcycle_threshold = 0.25;  ///< K-cycle: skip the second Krylov step below this residual ratio
  /// A solve whose residual sets no new minimum (by 1%) over this many iterations has stagnated.
  long stagnation_window = 25;
};

struct MultigridWorkspace;

/// The hierarchy is rebuilt by every solve (the system may change between solves); its memory is
/// kept in the solver object and reused by the next solve of a grid of the same size or smaller.
class MultigridSolver final : public Solver {
 public:
  /// Throws InputError on invalid parameters.
  explicit MultigridSolver(const MultigridParams& params = {});
  ~MultigridSolver() override;
  MultigridSolver(const MultigridSolver&) = delete;
  MultigridSolver& operator=(const MultigridSolver&) = delete;
  std::string_view name() const override { return "mg"; }
  /// Throws InputError if the system is not a 2n-point stencil on its grid (it always is when
  /// made by assemble_laplace).
  SolveReport solve(const LaplaceSystem& system, Eigen::VectorXd& u) override;
  /// The same solve straight from a grid's cells, without an assembled system: the unknowns and
  /// the stencil are those of assemble_laplace(grid) (its obstacles keep their kinds), and `u`
  /// comes back over every cell as scatter_field gives it (u on the unknowns, 1 on goals, 0
  /// elsewhere). A `u` of grid.size() values is the warm start (its values on the unknowns are
  /// used), any other size a cold start from 0. The same iterations, residual and report as the
  /// assembled system's solve; no index maps, so about 30 bytes a cell less memory.
  SolveReport solve(const Grid& grid, std::vector<double>& u);

  const MultigridParams& params() const { return params_; }
  /// Number of grid levels of the last solve's hierarchy (1 = the dense solve alone).
  int levels() const { return last_levels_; }
  /// Seconds spent building the hierarchy in the last solve (included in SolveReport::seconds).
  double setup_seconds() const { return last_setup_s_; }

 private:
  MultigridParams params_;
  std::unique_ptr<MultigridWorkspace> work_;
  int last_levels_ = 0;
  double last_setup_s_ = 0.0;
};

/// The multigrid parameters of the solver parameters: tol, max_iter and threads come from
/// `params` (max_iter 0 picks MultigridParams' default), the rest are the defaults.
MultigridParams multigrid_params(const SolverParams& params);

/// The factory's entry (make_solver(Method::Multigrid, params)): a MultigridSolver with
/// multigrid_params(params).
std::unique_ptr<Solver> make_multigrid_solver(const SolverParams& params);

}  // namespace hfgrid
