// The sparse direct solve with CHOLMOD (SuiteSparse), supernodal Cholesky: the reference truth
// every other solver is checked against.
#pragma once

#include "hfgrid/core/solver.h"

namespace hfgrid {

class CholmodSolver final : public Solver {
 public:
  std::string_view name() const override { return "cholmod"; }
  /// Analyse + factor + solve; `iterations` is 1 (0 for an empty system).
  SolveReport solve(const LaplaceSystem& system, Eigen::VectorXd& u) override;
};

}  // namespace hfgrid
