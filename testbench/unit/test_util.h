// Helpers shared by the unit tests: seeded random grids and reference solves.
#pragma once

#include <Eigen/CholmodSupport>
#include <random>

#include "hfgrid/core/field.h"
#include "hfgrid/core/grid.h"
#include "hfgrid/core/laplace_system.h"

namespace hfgrid::test {

/// Each cell an obstacle of `obstacle` kind with probability `density`, a few goals, seeded.
inline Grid random_grid(std::vector<Index> extents, std::vector<bool> periodic, double density, unsigned seed,
                        CellKind obstacle = CellKind::DirichletObstacle, int goals = 2) {
  Grid g{GridShape(std::move(extents), std::move(periodic))};
  std::mt19937_64 rng(seed);
  std::bernoulli_distribution blocked(density);
  for (Index i = 0; i < g.size(); ++i) g[i] = blocked(rng) ? obstacle : CellKind::Free;
  std::uniform_int_distribution<Index> cell(0, g.size() - 1);
  for (int k = 0; k < goals; ++k) g[cell(rng)] = CellKind::Goal;
  return g;
}

/// The reference solution by CHOLMOD, called through Eigen directly (not through hfgrid's solver).
inline Eigen::VectorXd cholmod_reference(const LaplaceSystem& s) {
  if (s.unknowns() == 0) return {};
  Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower> llt(s.a);
  return llt.solve(s.b);
}

inline double max_rel_diff(const Eigen::VectorXd& a, const Eigen::VectorXd& ref) {
  const double scale = std::max(ref.cwiseAbs().maxCoeff(), 1e-300);
  return (a - ref).cwiseAbs().maxCoeff() / scale;
}

}  // namespace hfgrid::test
