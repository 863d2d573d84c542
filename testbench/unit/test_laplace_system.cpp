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
  for (Index x = 0; x < n; ++x)
    EXPECT_NEAR(u[static_cast<std::size_t>(x)], 1.0 - double(x) / double(n), 1e-13);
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
      EXPECT_NEAR(u[static_cast<std::size_t>(g.shape().index(Coord{x, y}))], 1.0 - double(y) / double(h),
                  1e-12);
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
  check_polynomial({9, 8, 7},
                   [](const Coord& c) { return double(c[0] * c[0] + c[1] * c[1] - 2 * c[2] * c[2]); });
  check_polynomial({5, 6, 4, 5},
                   [](const Coord& c) { return double(c[0] * c[3] - c[1] * c[1] + c[2] * c[2]); });
}

TEST(LaplaceSystem, MatrixIsSymmetricMMatrix) {
  const auto g = test::random_grid({21, 19, 5}, {false, true, true}, 0.2, 7);
  const auto sys = assemble_laplace(g);
  const SparseMatrix at = sys.a.transpose();
  EXPECT_EQ((sys.a - at).norm(), 0.0);
  for (int k = 0; k < sys.a.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(sys.a, k); it; ++it) {
      if (it.row() == it.col())
        EXPECT_GT(it.value(), 0.0);
      else
        EXPECT_LT(it.value(), 0.0);
    }
}

// The assembly against a brute-force one written here from the paper's equations: unknowns are
// the free cells a breadth-first search from the clamped cells and the ring reaches through free
// cells (§3.2), and every row sums its faces with Coord arithmetic (no GridShape::neighbor),
// entries accumulated as triplets. Random maps of both obstacle kinds and their mixture, with
// periodic axes of extents 1, 2 and more, Neumann pockets and a fully periodic grid without a
// clamp (no unknown at all).
void expect_assembly_matches_brute_force(const Grid& g) {
  const GridShape& s = g.shape();
  const int n = s.dims();
  auto step = [&](const Coord& c, int a, int d, Coord& out) {
    out = c;
    Index& x = out[static_cast<std::size_t>(a)];
    x += d;
    if (x >= 0 && x < s.extent(a)) return true;
    if (!s.periodic(a)) return false;  // the ring
    x = (x + s.extent(a)) % s.extent(a);
    return true;
  };
  // flowing free cells by breadth-first search from every free cell next to a clamp or the ring
  std::vector<char> flow(static_cast<std::size_t>(g.size()), 0);
  std::vector<Index> queue;
  for (Index c = 0; c < g.size(); ++c) {
    if (g[c] != CellKind::Free) continue;
    const Coord cc = s.coord(c);
    bool seed = false;
    for (int a = 0; a < n; ++a)
      for (int d = -1; d <= 1; d += 2) {
        Coord nb;
        seed = seed || !step(cc, a, d, nb) || is_clamped(g.at(nb));
      }
    if (seed) {
      flow[static_cast<std::size_t>(c)] = 1;
      queue.push_back(c);
    }
  }
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const Coord cc = s.coord(queue[q]);
    for (int a = 0; a < n; ++a)
      for (int d = -1; d <= 1; d += 2) {
        Coord nb;
        if (!step(cc, a, d, nb) || g.at(nb) != CellKind::Free) continue;
        const Index k = s.index(nb);
        if (!flow[static_cast<std::size_t>(k)]) {
          flow[static_cast<std::size_t>(k)] = 1;
          queue.push_back(k);
        }
      }
  }
  std::vector<Index> id(static_cast<std::size_t>(g.size()), -1);
  Index m = 0, floating = 0;
  for (Index c = 0; c < g.size(); ++c) {
    if (flow[static_cast<std::size_t>(c)])
      id[static_cast<std::size_t>(c)] = m++;
    else if (g[c] == CellKind::Free)
      ++floating;
  }
  std::vector<Eigen::Triplet<double>> t;
  Eigen::VectorXd b = Eigen::VectorXd::Zero(m);
  for (Index c = 0; c < g.size(); ++c) {
    const Index i = id[static_cast<std::size_t>(c)];
    if (i < 0) continue;
    const Coord cc = s.coord(c);
    for (int a = 0; a < n; ++a)
      for (int d = -1; d <= 1; d += 2) {
        Coord nb;
        if (!step(cc, a, d, nb)) {  // the ring: u = 0
          t.emplace_back(i, i, 1.0);
          continue;
        }
        const Index k = s.index(nb);
        if (k == c) continue;  // extent 1, periodic: the cell itself
        const CellKind kind = g[k];
        if (kind == CellKind::NeumannObstacle) continue;
        t.emplace_back(i, i, 1.0);
        if (kind == CellKind::Goal) b[i] += 1.0;
        if (id[static_cast<std::size_t>(k)] >= 0) t.emplace_back(id[static_cast<std::size_t>(k)], i, -1.0);
      }
  }
  SparseMatrix ref(static_cast<int>(m), static_cast<int>(m));
  ref.setFromTriplets(t.begin(), t.end());

  for (LaplaceForm form : {LaplaceForm::Matrix, LaplaceForm::Stencil}) {
    const auto sys = assemble_laplace(g, form);
    ASSERT_EQ(sys.unknowns(), m) << s.to_string();
    EXPECT_EQ(sys.floating_cells, floating);
    for (Index c = 0; c < g.size(); ++c) {
      const Index i = id[static_cast<std::size_t>(c)];
      ASSERT_EQ(sys.unknown_of_cell[static_cast<std::size_t>(c)], i);
      if (i >= 0) {
        ASSERT_EQ(sys.cell_of_unknown[static_cast<std::size_t>(i)], c);
      }
    }
    EXPECT_EQ((sys.b - b).norm(), 0.0);
    EXPECT_EQ(sys.has_matrix(), form == LaplaceForm::Matrix || m == 0);
    const SparseMatrix a = form == LaplaceForm::Matrix ? sys.a : stencil_matrix(sys);
    ASSERT_TRUE(a.isCompressed());
    EXPECT_EQ(SparseMatrix(a - ref).norm(), 0.0) << s.to_string();
    for (int j = 0; j < a.outerSize(); ++j)  // each column in ascending row order, no duplicates
      for (int q = a.outerIndexPtr()[j] + 1; q < a.outerIndexPtr()[j + 1]; ++q)
        ASSERT_LT(a.innerIndexPtr()[q - 1], a.innerIndexPtr()[q]);
    // the residual in both forms: the stencil's own against the reference matrix's
    if (m > 0) {
      const Eigen::VectorXd u = Eigen::VectorXd::LinSpaced(m, 0.0, 1.0);
      const double expect = (b - ref * u).norm() / (b.norm() > 0.0 ? b.norm() : 1.0);
      EXPECT_NEAR(relative_residual(sys, u), expect, 1e-12 * (1.0 + expect));
    }
  }
}

TEST(LaplaceSystem, AssemblyMatchesABruteForceAssembly) {
  for (unsigned seed = 1; seed <= 3; ++seed) {
    for (CellKind kind : {CellKind::DirichletObstacle, CellKind::NeumannObstacle}) {
      expect_assembly_matches_brute_force(test::random_grid({23, 19}, {false, false}, 0.3, seed, kind));
      expect_assembly_matches_brute_force(
          test::random_grid({17, 2, 9}, {true, true, false}, 0.25, seed, kind));
      expect_assembly_matches_brute_force(
          test::random_grid({7, 1, 6, 5}, {false, true, true, true}, 0.2, seed, kind));
    }
    // both kinds in one map, Neumann pockets (floating cells) included
    Grid g = test::random_grid({31, 29}, {true, false}, 0.35, seed, CellKind::NeumannObstacle);
    for (Index c = 0; c < g.size(); c += 7)
      if (g[c] == CellKind::NeumannObstacle) g[c] = CellKind::DirichletObstacle;
    expect_assembly_matches_brute_force(g);
  }
  // axis 0 periodic with extents 1 and 2 (a line's two ends are then one cell, or each other)
  for (Index e0 : {1, 2})
    for (CellKind kind : {CellKind::DirichletObstacle, CellKind::NeumannObstacle})
      expect_assembly_matches_brute_force(test::random_grid({e0, 9, 8}, {true, false, true}, 0.2, 5, kind));
  // grids large enough to be assembled on every thread, with lines longer than the assembly's
  // chunk of unknowns: 2-D with axis 0 periodic, 3-D, and one long 1-D line
  for (CellKind kind : {CellKind::DirichletObstacle, CellKind::NeumannObstacle}) {
    expect_assembly_matches_brute_force(test::random_grid({700, 110}, {true, false}, 0.2, 11, kind));
    expect_assembly_matches_brute_force(test::random_grid({43, 41, 40}, {false, true, false}, 0.2, 12, kind));
    expect_assembly_matches_brute_force(test::random_grid({70000}, {false}, 0.05, 13, kind));
  }
  // every axis periodic, no clamp: nothing flows, no unknown
  Grid torus{GridShape({6, 5}, {true, true})};
  expect_assembly_matches_brute_force(torus);
  torus.set(Coord{2, 2}, CellKind::Source);  // one clamp: every cell flows
  expect_assembly_matches_brute_force(torus);
}

}  // namespace
}  // namespace hfgrid
