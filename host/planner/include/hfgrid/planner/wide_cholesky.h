// Sparse Cholesky factorisation of the free-cell Laplace matrix with triangular solves carried
// in wide-exponent arithmetic (wide.h), so that the harmonic field u = 1 - phi keeps its relative
// accuracy however small it gets.
//
// Why it works. A is a Stieltjes M-matrix (symmetric, positive definite, nonpositive
// off-diagonal; laplace_system.h). For its Cholesky factor A = L L^T every off-diagonal entry
// l_ij = (a_ij - sum_k l_ik l_jk) / l_jj is a sum of nonpositive terms (Golub & Van Loan,
// "Matrix Computations", 4th ed., Alg. 4.2.1, with the signs of an M-matrix; Fiedler & Ptak 1962:
// the Schur complements of an M-matrix are M-matrices), so L^{-1} >= 0 and both substitutions
// y_i = (b_i + sum_{j<i} |l_ij| y_j) / l_ii and u_i = (y_i + sum_{j>i} |l_ji| u_j) / l_ii add
// nonnegative terms only: no cancellation, and every u_i has a small relative error in any
// exponent range.
//
// What the factor must not lose. The factor itself is computed by CHOLMOD in double, where an
// entry below 2^-1074 becomes 0. With a fill-reducing ordering, the only link between two far
// apart points of a corridor is a Schur-complement entry of size exp(-a d), which underflows
// after a few hundred cells and cuts the far end off the goal. The elimination is therefore
// constrained (CAMD, Amestoy, Davis & Duff) to proceed in bands of the goal distance, farthest
// band first: a cell's nearer neighbours are then eliminated after it or within its band, so
// every path that carries the dominant part of u_i runs through entries no smaller than
// (1/2n)^band_width (2n = the stencil's neighbour count), inside the double range. Entries
// that do underflow only carry loops through the far field, whose relative weight is below
// 2^-1000. docs/planner.md gives the argument in full.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "hfgrid/core/laplace_system.h"
#include "hfgrid/planner/wide.h"

namespace hfgrid {

struct WideFactorStats {
  Index unknowns = 0;
  double nnz_l = 0;         ///< entries of L (CHOLMOD's lnz)
  int bands = 0;            ///< elimination bands used
  double order_s = 0.0;     ///< CAMD ordering, seconds
  double analyze_s = 0.0;   ///< CHOLMOD symbolic analysis, seconds
  double factor_s = 0.0;    ///< CHOLMOD numeric factorisation, seconds
  double solve_s = 0.0;     ///< the last wide solve, seconds
  bool supernodal = false;  ///< CHOLMOD chose the supernodal factorisation
  double flops = 0.0;       ///< CHOLMOD's flop count of the factorisation
};

class WideCholesky {
 public:
  WideCholesky();
  ~WideCholesky();
  WideCholesky(WideCholesky&&) noexcept;
  WideCholesky& operator=(WideCholesky&&) noexcept;
  WideCholesky(const WideCholesky&) = delete;
  WideCholesky& operator=(const WideCholesky&) = delete;

  /// Orders and factors `a` (symmetric, both triangles stored, as assemble_laplace makes it).
  /// `band[i] >= 0` is unknown i's elimination band: higher bands are eliminated first. Throws
  /// hfgrid::Error when CHOLMOD fails or `a` is not positive definite.
  void factor(const SparseMatrix& a, std::span<const int> band);

  /// The two halves of factor(): analyze() orders `a` and computes the symbolic factorisation;
  /// factorize() computes the numeric factor of a matrix with exactly the analysed pattern
  /// (explicit zeros allowed). Several matrices with one pattern (the Dirichlet and Neumann
  /// systems of one map differ only in values) share one analysis through copy_symbolic().
  /// `simplicial` keeps CHOLMOD from choosing its supernodal factorisation (see
  /// smallest_offdiagonal()).
  void analyze(const SparseMatrix& a, std::span<const int> band, bool simplicial = false);
  void factorize(const SparseMatrix& a);
  /// A new factorisation object holding a copy of this one's symbolic analysis (call after
  /// analyze(), before factorize()); it has its own CHOLMOD workspace, so the two may factorize
  /// and solve on different threads.
  WideCholesky copy_symbolic() const;

  /// Solves A u = b (b >= 0) with wide-exponent substitutions.
  std::vector<Wide> solve(const Eigen::VectorXd& b);
  /// Column i of A^{-1} (A u = e_i) with the same substitutions, into `x` in the factor's order:
  /// x[k] is u at unknown permutation()[k]. Const, so several threads may solve on one factor at
  /// once (each with its own `x`). The forward substitution visits only the columns on the
  /// elimination-tree path of i. Throws hfgrid::Error without a numeric factor.
  void solve_unit(Index i, std::vector<Wide>& x) const;
  /// The fill-reducing order: position k of the factor holds unknown permutation()[k] (empty
  /// before analyze()).
  std::span<const int> permutation() const;
  /// The smallest magnitude of an entry of L below its diagonal, +inf without one. In a
  /// simplicial factor of an M-matrix every such entry is a sum of same-signed terms and nonzero
  /// in exact arithmetic, so one far inside the double range was computed without losing a term
  /// that matters to underflow (docs/planner.md, "One factor for every goal"). Throws
  /// hfgrid::Error for a supernodal factor (its relaxed supernodes hold explicit zeros).
  double smallest_offdiagonal() const;

  const WideFactorStats& stats() const { return stats_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  WideFactorStats stats_;
};

}  // namespace hfgrid
