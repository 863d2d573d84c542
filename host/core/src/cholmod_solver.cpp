#include "hfgrid/core/cholmod_solver.h"

#include <Eigen/CholmodSupport>
#include <chrono>

namespace hfgrid {

SolveReport CholmodSolver::solve(const LaplaceSystem& system, Eigen::VectorXd& u) {
  const auto t0 = std::chrono::steady_clock::now();
  SolveReport r;
  r.method = "cholmod";
  if (system.unknowns() == 0) {
    u.resize(0);
    r.status = SolveStatus::Converged;
    r.reason = "no unknowns";
    return r;
  }
  Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower> llt;
  llt.analyzePattern(system.a);
  llt.factorize(system.a);
  if (llt.info() != Eigen::Success) {
    r.status = SolveStatus::NumericalFailure;
    r.reason = "CHOLMOD factorisation failed (matrix not positive definite?)";
  } else {
    u = llt.solve(system.b);
    r.iterations = 1;
    r.residual = relative_residual(system, u);
    if (llt.info() != Eigen::Success || !std::isfinite(r.residual)) {
      r.status = SolveStatus::NumericalFailure;
      r.reason = "CHOLMOD solve failed";
    } else {
      r.status = SolveStatus::Converged;
      r.reason = "direct solve";
    }
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace hfgrid
