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
  // CHOLMOD's long-index interface (cholmod_l_*): the factor of a 3-D grid outgrows 32-bit
  // indices long before the matrix does (128^3 fails with "problem too large" in cholmod_*).
  using LongMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, SuiteSparse_long>;
  const LongMatrix a(system.has_matrix() ? system.a : stencil_matrix(system));
  Eigen::CholmodSupernodalLLT<LongMatrix, Eigen::Lower> llt;
  llt.analyzePattern(a);
  if (llt.info() != Eigen::Success) {
    r.status = SolveStatus::NumericalFailure;
    r.reason = "CHOLMOD analysis failed (out of memory or problem too large)";
  } else {
    llt.factorize(a);
  }
  if (r.reason.empty() && llt.info() != Eigen::Success) {
    r.status = SolveStatus::NumericalFailure;
    r.reason = "CHOLMOD factorisation failed (matrix not positive definite, or out of memory)";
  } else if (r.reason.empty()) {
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
