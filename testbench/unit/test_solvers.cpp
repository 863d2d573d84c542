// Every solver against the CHOLMOD reference, exact solutions and the min-max principle.
#include <gtest/gtest.h>

#include "hfgrid/core/error.h"
#include "hfgrid/core/solver.h"
#include "test_util.h"

namespace hfgrid {
namespace {

using test::cholmod_reference;
using test::max_rel_diff;
using test::random_grid;

const Method kAll[] = {Method::Cholmod, Method::Jacobi,      Method::GaussSeidel,
                       Method::Sor,     Method::RedBlackSor, Method::Multigrid};

class EverySolver : public ::testing::TestWithParam<Method> {};

SolverParams tight() {
  SolverParams p;
  p.tol = 1e-13;
  return p;
}

void expect_matches_reference(const Grid& g, Method m) {
  const auto sys = assemble_laplace(g);
  const auto ref = cholmod_reference(sys);
  Eigen::VectorXd u;
  const auto rep = make_solver(m, tight())->solve(sys, u);
  ASSERT_TRUE(rep) << to_string(m) << ": " << rep.reason;
  EXPECT_LT(max_rel_diff(u, ref), 1e-8) << to_string(m) << " on " << g.shape().to_string();
  EXPECT_LE(rep.residual, 1e-13);
}

TEST_P(EverySolver, MatchesCholmodOnRandomMaps2D) {
  for (unsigned seed : {1u, 2u, 3u}) {
    expect_matches_reference(random_grid({31, 23}, {}, 0.2, seed), GetParam());
    expect_matches_reference(random_grid({30, 17}, {true, false}, 0.2, seed + 10), GetParam());
    expect_matches_reference(random_grid({21, 21}, {true, true}, 0.25, seed + 20, CellKind::NeumannObstacle),
                             GetParam());
  }
}

TEST_P(EverySolver, MatchesCholmodOnRandomMaps3D) {
  for (unsigned seed : {4u, 5u}) {
    expect_matches_reference(random_grid({10, 9, 8}, {false, false, true}, 0.2, seed), GetParam());
    expect_matches_reference(random_grid({9, 9, 7}, {true, false, true}, 0.2, seed + 3),
                             GetParam());  // odd periodic
  }
}

TEST_P(EverySolver, WarmStartFromTheSolutionNeedsNoWork) {
  const auto g = random_grid({25, 25}, {}, 0.2, 9);
  const auto sys = assemble_laplace(g);
  Eigen::VectorXd u = cholmod_reference(sys);
  const auto rep = make_solver(GetParam(), SolverParams{})->solve(sys, u);
  ASSERT_TRUE(rep);
  EXPECT_LE(rep.iterations, 1);
}

TEST_P(EverySolver, MinMaxPrincipleHoldsOverManySeeds) {
  // No interior strict extremum: every unknown lies within its neighbours' range, and 0 <= u <= 1.
  for (unsigned seed = 100; seed < 130; ++seed) {
    const auto kind = seed % 2 ? CellKind::NeumannObstacle : CellKind::DirichletObstacle;
    const auto g = random_grid({17, 15}, {seed % 3 == 0, false}, 0.3, seed, kind, 1 + int(seed % 3));
    const auto sys = assemble_laplace(g);
    Eigen::VectorXd u;
    ASSERT_TRUE(make_solver(GetParam(), tight())->solve(sys, u));
    const auto field = scatter_field(g, sys, u);
    const auto& s = g.shape();
    for (Index i = 0; i < sys.unknowns(); ++i) {
      const Index c = sys.cell_of_unknown[static_cast<std::size_t>(i)];
      double lo = 2.0, hi = -1.0;
      for (int a = 0; a < s.dims(); ++a)
        for (int d = -1; d <= 1; d += 2) {
          const Index n = s.neighbor(c, a, d);
          if (n >= 0 && g[n] == CellKind::NeumannObstacle) continue;
          const double v = n < 0 ? 0.0 : field[static_cast<std::size_t>(n)];
          lo = std::min(lo, v);
          hi = std::max(hi, v);
        }
      ASSERT_GE(u[i], lo - 1e-10) << "seed " << seed;
      ASSERT_LE(u[i], hi + 1e-10) << "seed " << seed;
      ASSERT_GE(u[i], -1e-12);
      ASSERT_LE(u[i], 1.0 + 1e-12);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Solvers, EverySolver, ::testing::ValuesIn(kAll),
                         [](const auto& p) { return std::string(to_string(p.param)); });

class IterativeSolver : public ::testing::TestWithParam<Method> {};

TEST_P(IterativeSolver, NonConvergenceIsReported) {
  const auto sys = assemble_laplace(random_grid({64, 64}, {}, 0.1, 3));
  SolverParams p;
  p.max_iter = 1;
  Eigen::VectorXd u;
  const auto rep = make_solver(GetParam(), p)->solve(sys, u);
  EXPECT_FALSE(rep);
  EXPECT_EQ(rep.status, SolveStatus::MaxIterations);
  EXPECT_EQ(rep.iterations, 1);
  EXPECT_GT(rep.residual, p.tol);
  EXPECT_FALSE(rep.reason.empty());
}

TEST_P(IterativeSolver, RoundOffFloorEndsTheSolveEarly) {
  // A tolerance below double round-off: the solve must stop at its floor, as stagnated (or as
  // converged only if the computed residual is exactly zero), not spin to the iteration limit.
  const auto sys = assemble_laplace(random_grid({40, 40}, {}, 0.1, 4));
  SolverParams p;
  p.tol = 1e-300;
  p.max_iter = 400000;
  Eigen::VectorXd u;
  const auto rep = make_solver(GetParam(), p)->solve(sys, u);
  EXPECT_LT(rep.iterations, p.max_iter) << rep.reason;
  if (rep.status == SolveStatus::Converged)
    EXPECT_LE(rep.residual, p.tol);
  else
    EXPECT_EQ(rep.status, SolveStatus::Stagnated) << rep.reason;
  EXPECT_LT(relative_residual(sys, u), 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Solvers, IterativeSolver,
                         ::testing::Values(Method::Jacobi, Method::GaussSeidel, Method::Sor,
                                           Method::RedBlackSor, Method::Multigrid),
                         [](const auto& p) { return std::string(to_string(p.param)); });

TEST(Solvers, ExactChainSolution) {
  // u = 1 - x / N on a chain (goal at 0, ring beyond N-1), every solver.
  Grid g{GridShape({50})};
  g[0] = CellKind::Goal;
  const auto sys = assemble_laplace(g);
  for (Method m : kAll) {
    Eigen::VectorXd u;
    ASSERT_TRUE(make_solver(m, tight())->solve(sys, u)) << to_string(m);
    for (Index i = 0; i < sys.unknowns(); ++i)
      EXPECT_NEAR(u[i], 1.0 - double(sys.cell_of_unknown[static_cast<std::size_t>(i)]) / 50.0, 1e-9)
          << to_string(m);
  }
}

TEST(Solvers, BadParametersAreInputErrors) {
  SolverParams p;
  p.omega = 2.0;
  EXPECT_THROW(make_solver(Method::Sor, p), InputError);
  p.omega = 0.0;
  EXPECT_THROW(make_solver(Method::RedBlackSor, p), InputError);
  p = SolverParams{};
  p.tol = -1.0;
  EXPECT_THROW(make_solver(Method::Jacobi, p), InputError);
  EXPECT_THROW(parse_method("newton"), InputError);
  EXPECT_EQ(parse_method("sor"), Method::Sor);
}

TEST(Solvers, EmptySystemConverges) {
  Grid g{GridShape({4, 4}), CellKind::DirichletObstacle};
  g[5] = CellKind::Goal;
  const auto sys = assemble_laplace(g);
  ASSERT_EQ(sys.unknowns(), 0);
  for (Method m : kAll) {
    Eigen::VectorXd u;
    EXPECT_TRUE(make_solver(m)->solve(sys, u)) << to_string(m);
  }
}

}  // namespace
}  // namespace hfgrid
