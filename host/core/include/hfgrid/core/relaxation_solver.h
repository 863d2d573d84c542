// The paper's relaxation methods (Connolly & Grupen 1993, §3.1, eqs. (4)-(6)), on the assembled
// free-cell system: Jacobi, Gauss-Seidel (lexicographic), SOR and red-black SOR.
//
// In the paper's 2-D notation, a Jacobi sweep is phi^{k+1}(x,y) = 1/4 (sum of the four neighbours)
// (eq. 4); Gauss-Seidel uses the new values as soon as they exist (eq. 5); SOR over-relaxes the
// Gauss-Seidel step by omega (eq. 6). With Neumann faces and clamped neighbours the 1/4 becomes
// 1/a_ii, which is what the row of A says.
#pragma once

#include "hfgrid/core/solver.h"

namespace hfgrid {

enum class Relaxation { Jacobi, GaussSeidel, Sor, RedBlackSor };

class RelaxationSolver final : public Solver {
 public:
  /// Throws InputError if omega is outside (0, 2) or tol <= 0.
  RelaxationSolver(Relaxation kind, const SolverParams& params);
  std::string_view name() const override;
  SolveReport solve(const LaplaceSystem& system, Eigen::VectorXd& u) override;

  /// Iterations between true-residual checks for Gauss-Seidel and SOR (Jacobi checks every
  /// sweep, since its residual comes free with the sweep).
  static constexpr long kCheckInterval = 10;
  /// A solve whose residual sets no new minimum over this many checks has stagnated.
  static constexpr long kStagnationChecks = 50;
  static constexpr long kDefaultMaxIterations = 2'000'000;

 private:
  Relaxation kind_;
  SolverParams params_;
};

}  // namespace hfgrid
