// A multigrid preconditioner for CVODE's Newton matrix P = I + alpha G on the grid, where G is
// the nodal conductance matrix (a weighted 2n-point stencil plus a diagonal clamp term) and
// alpha = gamma / C changes at every preconditioner setup.
//
// Unsmoothed aggregation on the structured grid (2^n boxes, piecewise-constant prolongation):
// the Galerkin coarse operator of a link-weighted stencil is again one (a coarse link is the sum
// of the fine links crossing between the two boxes, clamp and mass terms add up), so the
// hierarchy of G is built once per network and each setup only forms diag = m + alpha (c + sum w).
// V-cycle with a forward Gauss-Seidel sweep before and a backward one after the coarse correction; the
// correction is scaled by its energy-minimising factor (Braess 1995, "Towards algebraic
// multigrid for elliptic problems of second order", Computing 55; Vanek, Mandel & Brezina
// 1996 discuss the over-correction of unsmoothed aggregates), so the preconditioner varies
// slightly from call to call and the outer Krylov method is flexible GMRES (Saad 1993).
// The coarsest level (at most 512 cells) is solved by dense Cholesky.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "hfgrid/core/grid.h"
#include "hfgrid/emulator/network.h"

namespace hfgrid::emulator::detail {

class GridPreconditioner {
 public:
  /// `g_siemens` is G = -dI/dv over the state nodes in the network's CSC pattern (symmetric or
  /// symmetrised).
  void build(const Network& net, const std::vector<double>& g_values, bool symmetric);
  /// Forms the level diagonals and the coarsest factorisation of mass_scale I + alpha G
  /// (alpha in seconds per farad for CVODE's P; mass_scale 0 and alpha 1 for G itself).
  void setup(double alpha, double mass_scale = 1.0);
  /// z = P^{-1} r approximately (one V-cycle); r and z over the state nodes.
  void apply(const double* r, double* z);
  int levels() const { return static_cast<int>(lv_.size()); }
  /// y = (mass_scale I + alpha G) x over the state nodes.
  void apply_operator(const double* x, double* y) const;
  /// Solves (mass_scale I + alpha G) x = b by flexible CG with the V-cycle to ||r|| <= rel_tol
  /// ||b||; returns the iterations, or -1 when max_iter came first.
  int solve(const double* b, double* x, double rel_tol, int max_iter);

 private:
  struct Level {
    GridShape shape;
    int dirs = 0;            // 2n
    std::vector<Index> nbr;  // cells * dirs, -1 for none
    std::vector<double> w;   // cells * dirs, link weights (siemens)
    std::vector<double> clamp, mass, diag;
    std::vector<double> x, b, r;
    std::vector<Index> parent;  // cell -> cell of the next level
  };
  void smooth(Level& l, bool forward);
  void residual(Level& l);
  void vcycle(std::size_t k);
  void coarsen(const Level& f, Level& c);
  void finish_level(Level& l);

  std::vector<Level> lv_;
  std::vector<Index> cell_of_state_, state_of_cell_;
  double alpha_ = 0.0;
  Eigen::LLT<Eigen::MatrixXd> coarsest_;
};

}  // namespace hfgrid::emulator::detail
