// A multigrid preconditioner for CVODE's Newton matrix P = I + alpha G on the grid, where G is
// the nodal conductance matrix (a weighted 2n-point stencil plus a diagonal clamp term) and
// alpha = gamma / C changes at every preconditioner setup.
//
// Unsmoothed aggregation on the structured grid (2^n boxes, piecewise-constant prolongation):
// the Galerkin coarse operator of a link-weighted stencil is again one (a coarse link is the sum
// of the fine links crossing between the two boxes, clamp and mass terms add up; Braess 1995,
// "Towards algebraic multigrid for elliptic problems of second order", Computing 55), so the
// hierarchy of G is built once per network and each setup only forms d = m + alpha (c + sum w).
//
// The cycle is a fixed, symmetric positive definite linear operator, so the outer Krylov method
// can be plain preconditioned CG (SUNLinSol_PCG):
//  - smoother: red-black Gauss-Seidel, red then black before the coarse correction and black
//    then red after it (a level whose colouring breaks, an odd periodic axis, is swept
//    lexicographically forward before and backward after);
//  - W-cycle: each coarse level is solved by two iterations of the next level's cycle
//    (x1 = B b, x = x1 + B (b - A x1), symmetric when B is). Unsmoothed aggregation's coarse
//    correction is too weak for a V-cycle on many levels (Vanek, Mandel & Brezina 1996; Notay &
//    Vassilevski 2008 use a Krylov K-cycle for the same reason, which is not a fixed operator);
//    the W-cycle costs 2x the fine-level work in 2-D (measured at 256^2: 398 PCG iterations
//    instead of the V-cycle's 538 at the same CPU time; a gap expected to widen with more levels);
//  - unscaled Galerkin coarse correction (an A-orthogonal projection), so every cycle is an
//    A-norm contraction and B is SPD;
//  - the coarsest level (at most 64 cells) is solved by dense Cholesky;
//  - cells of a component of the link graph without a supply (a Neumann obstacle node, a free
//    region enclosed by Neumann obstacles; the MOSFET model's GMIN does not count) are left off
//    the coarse levels: they get the fine smoother only, so B is block diagonal, as P is.
//    Otherwise the coarse correction of a box spreads the residual of its supplied cells into
//    them; in P those nodes have an eigenvalue 1 (the charge of a floating region never decays),
//    so every Krylov solve left a small error there that added up: floating nodes drifted by
//    4e-5 to 7e-5 V (linear model) and up to 3 V (MOSFET model, GMRES) over a settle run, and the
//    run never certified a 12-14-bit tolerance. With B block diagonal, a floating region at rest
//    (zero right-hand side) stays exactly at rest in CG and GMRES.
// Everything is single precision (the preconditioner only has to be close to P^{-1}; CVODE's
// Krylov tolerance is a few digits); lines of the large levels are processed with OpenMP.
//
// Shared with the core's multigrid solver (hfgrid/core/multigrid_parts.h), because the
// mathematics is the same: the levels' lines and the 2^n-box maps between them, reading a link
// off a matrix column (link_of) and summing a cell's links (incident_links), the Gauss-Seidel
// smoother and its line kernels, the Galerkin aggregation of the links, the piecewise-constant
// prolongation and the coarsest Cholesky solve. Not shared, and why:
//  - the operator: the core solves one assembled Laplace matrix and rebuilds its hierarchy per
//    solve (its fine level may be the unit form, its outer operator double precision);
//    here one hierarchy of G serves every alpha, so the links stay those of G and are scaled by
//    alpha where the kernels read them (NewtonStencil), the diagonals are re-formed per setup
//    with the per-node capacitance term m, and the fine level is read off the network's CSC
//    pattern by state node rather than off a LaplaceSystem by unknown;
//  - the cycle: the core's K-cycle (Krylov steps on the coarse levels) is not a fixed linear
//    operator and needs the core's flexible outer CG; PCG here needs the fixed W-cycle, and the
//    smoother ordered by SeamOrder::WholeLevel, exactly symmetric where red-black breaks;
//  - the floating components above (keep): the core's Laplace system has none (they are not
//    unknowns), so its aggregation, restriction and prolongation have no mask;
//  - the coarsening stops at 64 cells: the core's split-box test would stop it early on mazes
//    and leave a large coarsest level, which the W-cycle visits 2^(levels-1) times;
//  - the residual is its own kernel (it is needed alone on the coarse levels for the second W
//    iteration, and on one colour only after the pre-smoothing); the core fuses it into the
//    restriction.
#pragma once

#include <cstdint>
#include <vector>

#include "hfgrid/core/grid.h"
#include "hfgrid/core/multigrid_parts.h"
#include "hfgrid/emulator/network.h"

namespace hfgrid::emulator::detail {

class GridPreconditioner {
 public:
  /// `g_values` is G = -dI/dv (siemens) on the network's CSC pattern, symmetric (or
  /// symmetrised). `threads`: OpenMP threads for the levels of at least 2^16 cells.
  void build(const Network& net, const std::vector<double>& g_values, int threads = 1);
  /// Forms the level diagonals and the coarsest factorisation of mass_scale I + alpha G
  /// (alpha in seconds per farad for CVODE's P; mass_scale 0 and alpha 1 for G itself).
  void setup(double alpha, double mass_scale = 1.0);
  /// z = B r ~ P^{-1} r (one W-cycle); r and z over the state nodes (may alias).
  void apply(const double* r, double* z);
  int levels() const { return static_cast<int>(lv_.size()); }

 private:
  /// A level: its lines (multigrid_parts.h; colours by SeamOrder::WholeLevel) and the stencil of
  /// G with the diagonal of P.
  struct Level : multigrid::LevelLines {
    std::vector<std::vector<float>> w;  // w[a][i]: weight of the link from i to its +1 neighbour
    std::vector<float> clamp, mass, gdiag, d, dinv;
    std::vector<float> keep;  // fine level: 1 for cells of supplied components, 0 else (empty: all 1)
    std::vector<float> x, b, r, xs, bs;  // work vectors
  };
  /// Zero link, clamp and mass terms on the level's cells.
  static void clear_stencil(Level& l);
  /// Sets f.keep: cells of components (of the link graph) without a supply term are kept off
  /// the coarse levels (see the header comment).
  void mark_unsupplied(Level& f);
  void finish_level(Level& l);
  void coarsen(Level& f, Level& c);
  /// The smoother of multigrid_parts.h on P (forward: before the coarse correction, from x = 0).
  void smooth(Level& l, bool forward);
  /// r = b - A x on every cell (colour -1) or on the cells of one colour, 0 on the other.
  void residual(Level& l, int colour);
  void cycle(std::size_t k);
  bool parallel(const Level& l) const;

  std::vector<Level> lv_;
  std::vector<Index> cell_of_state_;
  bool identity_map_ = true;  // state s is cell s
  double alpha_ = 0.0;
  int threads_ = 1;
  multigrid::CoarsestSolve coarsest_;
};

}  // namespace hfgrid::emulator::detail
