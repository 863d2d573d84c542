// The assembled system against exact discrete solutions.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "hfgrid/core/laplace_system.h"
#include "test_util.h"

namespace hfgrid {
namespace {

using test::cholmod_reference;

TEST(LaplaceSystem, ChainIsLinearBetweenGoalAndRing) {
  // Cells 0..N-1, goal at 0, the ring at x = N holds phi = 1: u = 1 - phi = 1 - x / N exactly.
  const Index n = 37;
  Grid g{GridShape({n})};
  g[0] = CellKind::Goal;
  const auto sys = assemble_laplace(g);
  ASSERT_EQ(sys.unknowns(), n - 1);
  const auto u = scatter_field(g, sys, cholmod_reference(sys));
  for (Index x = 0; x < n; ++x) EXPECT_NEAR(u[static_cast<std::size_t>(x)], 1.0 - double(x) / double(n), 1e-13);
}

TEST(LaplaceSystem, NeumannEndCarriesNoFluxSoTheChainIsAtTheGoal) {
  // The Neumann obstacle at the right end shields the ring: the only clamp is the goal.
  const Index n = 20;
  Grid g{GridShape({n})};
  g[0] = CellKind::Goal;
  g[n - 1] = CellKind::NeumannObstacle;
  const auto u = scatter_field(g, assemble_laplace(g), cholmod_reference(assemble_laplace(g)));
  for (Index x = 0; x < n - 1; ++x) EXPECT_NEAR(u[static_cast<std::size_t>(x)], 1.0, 1e-12);
}

TEST(LaplaceSystem, PeriodicRingBetweenGoalAndSourceIsPiecewiseLinear) {
  const Index n = 40;  // goal at 0, source at n/2: u = 1 - d / (n/2), d the distance round the ring
  Grid g{GridShape({n}, {true})};
  g[0] = CellKind::Goal;
  g[n / 2] = CellKind::Source;
  const auto sys = assemble_laplace(g);
  const auto u = scatter_field(g, sys, cholmod_reference(sys));
  for (Index x = 0; x < n; ++x) {
    const double d = double(std::min(x, n - x));
    EXPECT_NEAR(u[static_cast<std::size_t>(x)], 1.0 - d / double(n / 2), 1e-12) << "x=" << x;
  }
}

TEST(LaplaceSystem, PeriodicCylinderIsLinearAcrossItsAxis) {
  // x periodic, a goal row at y = 0, the ring beyond y = H-1: u = 1 - y / H for every x.
  const Index w = 9, h = 13;
  Grid g{GridShape({w, h}, {true, false})};
  for (Index x = 0; x < w; ++x) g.set(Coord{x, 0}, CellKind::Goal);
  const auto sys = assemble_laplace(g);
  const auto u = scatter_field(g, sys, cholmod_reference(sys));
  for (Index y = 0; y < h; ++y)
    for (Index x = 0; x < w; ++x)
      EXPECT_NEAR(u[static_cast<std::size_t>(g.shape().index(Coord{x, y}))], 1.0 - double(y) / double(h), 1e-12);
}

TEST(LaplaceSystem, ComponentWithoutClampCarriesNoFlow) {
  // A pocket walled by Neumann obstacles, away from the ring and the goal: phi = 1 (u = 0).
  Grid g{GridShape({7, 7})};
  for (Index i = 1; i <= 5; ++i)
    for (Index j : {Index{1}, Index{5}}) {
      g.set(Coord{i, j}, CellKind::NeumannObstacle);
      g.set(Coord{j, i}, CellKind::NeumannObstacle);
    }
  g.set(Coord{0, 0}, CellKind::Goal);
  const auto sys = assemble_laplace(g);
  EXPECT_EQ(sys.floating_cells, 9);  // the 3x3 inside
  const auto u = scatter_field(g, sys, cholmod_reference(sys));
  EXPECT_EQ(u[static_cast<std::size_t>(g.shape().index(Coord{3, 3}))], 0.0);
  EXPECT_GT(u[static_cast<std::size_t>(g.shape().index(Coord{0, 1}))], 0.0);
}

// Discrete harmonic polynomials with matching Dirichlet data on the ring: the assembled matrix
// must reproduce them exactly (the 2n-point stencil annihilates them).
void check_polynomial(std::vector<Index> extents, const std::function<double(const Coord&)>& p) {
  Grid g{GridShape(extents)};
  auto sys = assemble_laplace(g);
  const auto& s = g.shape();
  for (Index i = 0; i < sys.unknowns(); ++i) {
    const Coord c = s.coord(sys.cell_of_unknown[static_cast<std::size_t>(i)]);
    double rhs = 0.0;
    for (int a = 0; a < s.dims(); ++a)
      for (int d = -1; d <= 1; d += 2) {
        Coord n = c;
        n[static_cast<std::size_t>(a)] += d;
        if (!s.contains(n)) rhs += p(n);  // a ring cell carries the polynomial's value
      }
    sys.b[i] = rhs;
  }
  const auto u = cholmod_reference(sys);
  double scale = 0.0;
  for (Index i = 0; i < sys.unknowns(); ++i) scale = std::max(scale, std::abs(p(s.coord(i))));
  for (Index i = 0; i < sys.unknowns(); ++i)
    ASSERT_NEAR(u[i], p(s.coord(sys.cell_of_unknown[static_cast<std::size_t>(i)])), 1e-10 * scale);
}

TEST(LaplaceSystem, HarmonicPolynomials2D) {
  check_polynomial({23, 17}, [](const Coord& c) { return double(c[0] * c[0] - c[1] * c[1]); });
  check_polynomial({23, 17}, [](const Coord& c) { return double(c[0] * c[1]) + 3.0; });
  check_polynomial({15, 19}, [](const Coord& c) {
    const double x = double(c[0]) - 7.0, y = double(c[1]) - 9.0;
    return x * x * x - 3.0 * x * y * y;
  });
}

TEST(LaplaceSystem, HarmonicPolynomials3DAnd4D) {
  check_polynomial({9, 8, 7}, [](const Coord& c) { return double(c[0] * c[0] + c[1] * c[1] - 2 * c[2] * c[2]); });
  check_polynomial({5, 6, 4, 5}, [](const Coord& c) { return double(c[0] * c[3] - c[1] * c[1] + c[2] * c[2]); });
}

TEST(LaplaceSystem, MatrixIsSymmetricMMatrix) {
  const auto g = test::random_grid({21, 19, 5}, {false, true, true}, 0.2, 7);
  const auto sys = assemble_laplace(g);
  const SparseMatrix at = sys.a.transpose();
  EXPECT_EQ((sys.a - at).norm(), 0.0);
  for (int k = 0; k < sys.a.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(sys.a, k); it; ++it) {
      if (it.row() == it.col()) EXPECT_GT(it.value(), 0.0);
      else EXPECT_LT(it.value(), 0.0);
    }
}

}  // namespace
}  // namespace hfgrid
