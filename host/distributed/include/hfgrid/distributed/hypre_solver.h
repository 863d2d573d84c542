// hypre's solvers on the distributed Laplace system:
//  - Struct: PCG preconditioned by one PFMG V-cycle (Ashby & Falgout, "A parallel multigrid
//    preconditioned conjugate gradient algorithm for groundwater flow simulations", Nucl. Sci.
//    Eng. 124 (1996) 145-159), on the rank's box, for 1-D to 3-D grids (hypre's struct interface
//    stops at 3-D). Cells that are not unknowns get identity rows with right-hand side 0. With
//    Neumann obstacles PFMG can break down (see hypre_solver.cpp) and SMG preconditions instead;
//    SMG needs power-of-two periodic extents.
//  - IJ: PCG preconditioned by one BoomerAMG V-cycle (Henson & Yang, "BoomerAMG: a parallel
//    algebraic multigrid solver and preconditioner", Appl. Numer. Math. 41 (2002) 155-177) on
//    the unknowns' rows alone, for any dimension. HMIS coarsening with extended+i interpolation
//    (at most 4 entries a row) and hybrid symmetric Gauss-Seidel smoothing, as recommended for
//    3-D and higher Laplacians (De Sterck, Falgout, Nolting, Yang, Numer. Linear Algebra Appl.
//    15 (2008) 115-139).
// Both stop on the relative residual ||b - A u||_2 / ||b||_2 <= tol, the criterion of every hfgrid
// solver, and the reported residual is recomputed from A and u after the solve.
#pragma once

#include <mpi.h>
#include <string>
#include <string_view>
#include <vector>

#include "hfgrid/core/solver.h"
#include "hfgrid/distributed/distributed_system.h"

namespace hfgrid::distributed {

/// Auto picks, per solve, Struct (PFMG) for 1-D to 3-D systems without Neumann obstacles and
/// BoomerAmg otherwise (a mixed field may use both, one per component).
enum class HypreMethod { Auto, Struct, BoomerAmg };

/// Parses "auto|struct|boomeramg" for a grid of `dims` axes; struct on more than 3 axes is an
/// InputError naming `what`.
HypreMethod parse_hypre_method(const std::string& text, int dims, const std::string& what = "--mpi-solver");
std::string_view to_string(HypreMethod method);

/// Seconds this rank spent in each phase (wall time, MPI_Wtime).
struct PhaseTimes {
  double assemble_s = 0.0;  ///< block, components, numbering, rows into hypre
  double setup_s = 0.0;     ///< hypre preconditioner set-up
  double solve_s = 0.0;     ///< hypre PCG iterations and the residual check
};

/// Collective: solves the system; `u_own` receives u per own cell in box order (0 on cells that
/// are not unknowns). `tol` and `max_iter` come from `params` (max_iter 0: 500). Non-convergence
/// is reported in the status.
SolveReport solve_hypre(MPI_Comm comm, const LocalBlock& block, const DistributedSystem& sys,
                        HypreMethod method, const SolverParams& params, std::vector<double>& u_own,
                        PhaseTimes& times);

}  // namespace hfgrid::distributed
