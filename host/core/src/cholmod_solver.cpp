#include "hfgrid/core/cholmod_solver.h"

#include <cmath>

#include "hfgrid/core/stopwatch.h"
#include "hfgrid/core/suitesparse_library.h"

namespace hfgrid {

namespace {

// CHOLMOD's long-index interface (cholmod_l_*): the factor of a 3-D grid outgrows 32-bit indices
// long before the matrix does (128^3 fails with "problem too large" in cholmod_*).
using LongMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, SuiteSparse_long>;

// CHOLMOD's workspace and the factor (long interface): a supernodal LL^T, left as CHOLMOD computes it (what
// Eigen's CholmodSupernodalLLT asks for)
struct Factorisation : suitesparse::Session<SuiteSparse_long> {
  Factorisation() {
    common.supernodal = CHOLMOD_SUPERNODAL;
    common.final_asis = 1;
  }
};

}  // namespace

SolveReport CholmodSolver::solve(const LaplaceSystem& system, Eigen::VectorXd& u) {
  const auto t0 = SteadyClock::now();
  SolveReport r;
  r.method = "cholmod";
  auto finish = [&](SolveStatus status, const char* reason) {
    r.status = status;
    r.reason = reason;
    r.seconds = seconds_since(t0);
    return r;
  };
  if (system.unknowns() == 0) {
    u.resize(0);
    return finish(SolveStatus::Converged, "no unknowns");
  }
  LongMatrix a(system.has_matrix() ? system.a : stencil_matrix(system));
  a.makeCompressed();
  Factorisation chol;
  cholmod_sparse av = suitesparse::symmetric_view(a);
  chol.factor = chol.lib.l_analyze(&av, &chol.common);
  if (chol.factor == nullptr || chol.common.status < CHOLMOD_OK)
    return finish(SolveStatus::NumericalFailure,
                  "CHOLMOD analysis failed (out of memory or problem too large)");
  chol.lib.l_factorize(&av, chol.factor, &chol.common);
  if (chol.common.status < CHOLMOD_OK || chol.factor->minor != chol.factor->n)
    return finish(SolveStatus::NumericalFailure,
                  "CHOLMOD factorisation failed (matrix not positive definite, or out of memory)");
  cholmod_dense bv{};
  bv.nrow = bv.nzmax = bv.d = static_cast<std::size_t>(system.unknowns());
  bv.ncol = 1;
  bv.x = const_cast<double*>(system.b.data());  // read only (cholmod_l_solve's B is an input)
  bv.xtype = CHOLMOD_REAL;
  bv.dtype = CHOLMOD_DOUBLE;
  cholmod_dense* x = chol.lib.l_solve(CHOLMOD_A, chol.factor, &bv, &chol.common);
  if (x == nullptr) return finish(SolveStatus::NumericalFailure, "CHOLMOD solve failed");
  u = Eigen::Map<const Eigen::VectorXd>(static_cast<const double*>(x->x), system.unknowns());
  chol.lib.l_free_dense(&x, &chol.common);
  r.iterations = 1;
  r.residual = relative_residual(system, u);
  if (!std::isfinite(r.residual)) return finish(SolveStatus::NumericalFailure, "CHOLMOD solve failed");
  return finish(SolveStatus::Converged, "direct solve");
}

}  // namespace hfgrid
