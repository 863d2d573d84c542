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
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cstdint>
#include <vector>

#include "hfgrid/core/grid.h"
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
  struct Level {
    int n = 1;
    std::array<Index, kMaxDims> e{}, s{};
    std::array<bool, kMaxDims> per{};
    Index cells = 0, e0 = 1, lines = 0;
    bool red_black = true;           // two colours are a valid colouring of the stencil
    std::vector<Index> lp, lm;       // [L * (n-1) + a-1]: first cell of the +/- neighbour line, or -1
    std::vector<std::uint8_t> lpar;  // parity of the coordinates of axes >= 1 of line L
    std::vector<Index> parent_base;  // first cell of the coarse line that line L restricts to
    std::vector<Index> child_begin, child_lines;  // finer lines restricting to line L (CSR)
    std::vector<std::vector<float>> w;            // w[a][i]: weight of the link from i to its +1 neighbour
    std::vector<float> zeros;                     // e0 zeros: weights of a missing - neighbour line
    std::vector<float> clamp, mass, gdiag, d, dinv;
    std::vector<float> keep;  // fine level: 1 for cells of supplied components, 0 else (empty: all 1)
    std::vector<float> x, b, r, xs, bs;  // work vectors
  };
  void init_geometry(Level& l, int n, const std::array<Index, kMaxDims>& e,
                     const std::array<bool, kMaxDims>& per);
  /// Sets f.keep: cells of components (of the link graph) without a supply term are kept off
  /// the coarse levels (see the header comment).
  void mark_unsupplied(Level& f);
  void finish_level(Level& l);
  void coarsen(Level& f, Level& c);
  /// Gauss-Seidel on colour `colour` (0 red, 1 black) or, for -1 / -2, a lexicographic forward /
  /// backward sweep (levels without a red-black colouring).
  void relax(Level& l, int colour);
  /// r = b - A x on every cell (colour -1) or on the cells of one colour, 0 on the other.
  void residual(Level& l, int colour);
  void cycle(std::size_t k);
  bool parallel(const Level& l) const;

  std::vector<Level> lv_;
  std::vector<Index> cell_of_state_;
  bool identity_map_ = true;  // state s is cell s
  double alpha_ = 0.0;
  int threads_ = 1;
  Eigen::LLT<Eigen::MatrixXd> coarsest_;
  Eigen::VectorXd coarsest_rhs_;
};

}  // namespace hfgrid::emulator::detail
