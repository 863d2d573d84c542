// Tests of the multigrid solver: every solution against CHOLMOD (Eigen's CholmodSupernodalLLT on
// the assembled matrix, independent of hfgrid's solvers), iteration bounds (h-independence), warm
// starts, and the reporting of non-convergence and bad input; and of the parts it shares with the
// emulator's W-cycle (multigrid_parts.h) against dense matrices built from cell coordinates.
#include "hfgrid/core/multigrid_solver.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <random>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#if defined(_OPENMP) && defined(__linux__)
#include <omp.h>
#endif
#if defined(__linux__)
#include <sched.h>
#endif

#include "hfgrid/core/error.h"
#include "hfgrid/core/map_io.h"
#include "hfgrid/core/multigrid_parts.h"
#include "hfgrid/core/parallel_for.h"
#include "hfgrid/core/spread_async.h"
#include "test_util.h"

namespace hfgrid {
namespace {

using test::cholmod_reference;
using test::max_rel_diff;
using test::random_grid;

/// A serpentine corridor of width `width`: walls of `wall` kind every width+1 rows, each with a
/// gap of `width` cells at alternating ends; the goal at the far end (a long 1-D-like problem).
Grid serpentine(Index w, Index h, Index width, CellKind wall) {
  Grid g{GridShape({w, h})};
  int k = 0;
  for (Index y = width; y < h; y += width + 1, ++k)
    for (Index x = 0; x < w; ++x) {
      const bool gap = k % 2 == 0 ? x >= w - width : x < width;
      if (!gap) g[y * w + x] = wall;
    }
  g[0] = CellKind::Goal;
  return g;
}

/// A perfect maze (randomised depth-first search) with corridors `width` wide and walls 1 wide.
Grid dfs_maze(Index nodes_x, Index nodes_y, Index width, CellKind wall, unsigned seed) {
  const Index pitch = width + 1;
  const Index w = nodes_x * pitch + 1, h = nodes_y * pitch + 1;
  Grid g{GridShape({w, h}), wall};
  auto carve = [&](Index x0, Index y0, Index x1, Index y1) {
    for (Index y = y0; y < y1; ++y)
      for (Index x = x0; x < x1; ++x) g[y * w + x] = CellKind::Free;
  };
  std::vector<char> seen(static_cast<std::size_t>(nodes_x * nodes_y), 0);
  std::mt19937_64 rng(seed);
  std::vector<Index> stack{0};
  seen[0] = 1;
  carve(1, 1, 1 + width, 1 + width);
  while (!stack.empty()) {
    const Index cur = stack.back();
    const Index cx = cur % nodes_x, cy = cur / nodes_x;
    std::vector<Index> next;
    if (cx > 0 && !seen[static_cast<std::size_t>(cur - 1)]) next.push_back(cur - 1);
    if (cx + 1 < nodes_x && !seen[static_cast<std::size_t>(cur + 1)]) next.push_back(cur + 1);
    if (cy > 0 && !seen[static_cast<std::size_t>(cur - nodes_x)]) next.push_back(cur - nodes_x);
    if (cy + 1 < nodes_y && !seen[static_cast<std::size_t>(cur + nodes_x)]) next.push_back(cur + nodes_x);
    if (next.empty()) {
      stack.pop_back();
      continue;
    }
    const Index nb = next[std::uniform_int_distribution<std::size_t>(0, next.size() - 1)(rng)];
    seen[static_cast<std::size_t>(nb)] = 1;
    const Index nx = nb % nodes_x, ny = nb / nodes_x;
    carve(1 + std::min(cx, nx) * pitch, 1 + std::min(cy, ny) * pitch, 1 + std::max(cx, nx) * pitch + width,
          1 + std::max(cy, ny) * pitch + width);
    stack.push_back(nb);
  }
  g[(h - 2) * w + (w - 2)] = CellKind::Goal;
  return g;
}

/// A street map: building blocks (obstacles of `wall` kind) of random sizes separated by streets
/// 2 or 3 cells wide, some blocks missing (squares), like the MovingAI city maps.
Grid street_map(Index w, Index h, CellKind wall, unsigned seed) {
  Grid g{GridShape({w, h})};
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<Index> block(6, 20), street(2, 3);
  std::bernoulli_distribution square(0.15);
  for (Index y0 = 0; y0 < h;) {
    const Index bh = block(rng);
    for (Index x0 = 0; x0 < w;) {
      const Index bw = block(rng);
      if (!square(rng))
        for (Index y = y0; y < std::min(h, y0 + bh); ++y)
          for (Index x = x0; x < std::min(w, x0 + bw); ++x) g[y * w + x] = wall;
      x0 += bw + street(rng);
    }
    y0 += bh + street(rng);
  }
  for (Index i = 0; i < g.size(); ++i)
    if (g[i] == CellKind::Free) {
      g[i] = CellKind::Goal;
      break;
    }
  return g;
}

struct Solved {
  LaplaceSystem system;
  Eigen::VectorXd u;
  SolveReport report;
  int level_count = 0;  ///< MultigridSolver::levels() of the solve
};

Solved solve_mg(const Grid& g, MultigridParams p = {}) {
  Solved s{assemble_laplace(g), {}, {}};
  MultigridSolver mg(p);
  s.report = mg.solve(s.system, s.u);
  s.level_count = mg.levels();
  return s;
}

/// The solve straight from the grid's cells: the field over every cell against scatter_field of
/// CHOLMOD's solution (u on the unknowns to 1e-8 relative, exactly 1 on goals and 0 elsewhere),
/// in the iterations of the assembled system's solve `assembled`, its residual the true one.
void expect_grid_solve_matches(const Grid& g, const MultigridParams& p, const SolveReport& assembled,
                               const Eigen::VectorXd& ref, const LaplaceSystem& sys) {
  MultigridSolver mg(p);
  std::vector<double> field;
  const SolveReport rep = mg.solve(g, field);
  EXPECT_EQ(rep.status, SolveStatus::Converged) << rep.reason;
  EXPECT_EQ(rep.iterations, assembled.iterations) << g.shape().to_string();
  EXPECT_GT(mg.levels(), 0);
  ASSERT_EQ(static_cast<Index>(field.size()), g.size());
  const std::vector<double> want = scatter_field(g, sys, ref);
  Eigen::VectorXd on_unknowns(sys.unknowns());
  for (Index j = 0; j < sys.unknowns(); ++j)
    on_unknowns[j] = field[static_cast<std::size_t>(sys.cell_of_unknown[j])];
  EXPECT_LT(max_rel_diff(on_unknowns, ref), 1e-8) << g.shape().to_string();
  EXPECT_NEAR(rep.residual, relative_residual(sys, on_unknowns),
              1e-3 * rep.residual + 1e-15);  // 1e-15: round-off
  Index others_differ = 0;
  for (Index c = 0; c < g.size(); ++c)
    if (sys.unknown_of_cell[static_cast<std::size_t>(c)] < 0)
      others_differ += field[static_cast<std::size_t>(c)] != want[static_cast<std::size_t>(c)] ? 1 : 0;
  EXPECT_EQ(others_differ, 0) << g.shape().to_string();
}

/// Solves with multigrid (tolerance 1e-12) and compares with CHOLMOD to 1e-8 relative, from the
/// assembled matrix, from the stencil alone and straight from the grid's cells.
void expect_matches_cholmod(const Grid& g, long max_iterations = 60) {
  MultigridParams p;
  p.tol = 1e-12;
  const Solved s = solve_mg(g, p);
  ASSERT_GT(s.system.unknowns(), 0);
  EXPECT_EQ(s.report.status, SolveStatus::Converged) << s.report.reason;
  EXPECT_LE(s.report.iterations, max_iterations) << g.shape().to_string();
  EXPECT_LE(relative_residual(s.system, s.u), 1e-12);
  const Eigen::VectorXd ref = cholmod_reference(s.system);
  EXPECT_LT(max_rel_diff(s.u, ref), 1e-8) << g.shape().to_string();
  // the same system as a stencil only (no matrix): the fine level is read off the grid's links
  const LaplaceSystem stencil = assemble_laplace(g, LaplaceForm::Stencil);
  ASSERT_FALSE(stencil.has_matrix());
  MultigridSolver mg(p);
  Eigen::VectorXd u;
  const SolveReport rep = mg.solve(stencil, u);
  EXPECT_EQ(rep.status, SolveStatus::Converged) << rep.reason;
  EXPECT_EQ(rep.iterations, s.report.iterations) << g.shape().to_string();
  EXPECT_LE(relative_residual(s.system, u), 1e-12);
  EXPECT_LT(max_rel_diff(u, ref), 1e-8) << g.shape().to_string();
  expect_grid_solve_matches(g, p, s.report, ref, s.system);
}

TEST(Multigrid, Random2DDirichletMatchesCholmod) {
  for (unsigned seed = 1; seed <= 3; ++seed) expect_matches_cholmod(random_grid({67, 45}, {}, 0.2, seed), 30);
}

TEST(Multigrid, Random2DNeumannAndPeriodicMatchesCholmod) {
  // Odd and even periodic extents, Neumann obstacles (the field is carried by the ring and goals).
  expect_matches_cholmod(random_grid({37, 29}, {true, true}, 0.2, 4, CellKind::NeumannObstacle, 3));
  expect_matches_cholmod(random_grid({40, 33}, {true, false}, 0.2, 5, CellKind::NeumannObstacle, 3));
  expect_matches_cholmod(random_grid({31, 64}, {false, true}, 0.25, 6, CellKind::DirichletObstacle, 3));
}

TEST(Multigrid, Random3DMatchesCholmod) {
  expect_matches_cholmod(random_grid({21, 18, 15}, {false, false, true}, 0.2, 7));
  expect_matches_cholmod(random_grid({16, 17, 12}, {true, true, true}, 0.2, 8, CellKind::NeumannObstacle, 3));
}

TEST(Multigrid, MixedObstacleKindsMatchCholmod) {
  Grid g = random_grid({50, 40}, {false, true}, 0.1, 9, CellKind::NeumannObstacle, 2);
  std::mt19937_64 rng(10);
  std::bernoulli_distribution pick(0.1);
  for (Index i = 0; i < g.size(); ++i)
    if (g[i] == CellKind::Free && pick(rng)) g[i] = CellKind::DirichletObstacle;
  g[7] = CellKind::Source;
  expect_matches_cholmod(g);
}

TEST(Multigrid, MazesMatchCholmod) {
  for (Index width = 1; width <= 4; ++width) {
    SCOPED_TRACE("corridor width " + std::to_string(width));
    expect_matches_cholmod(dfs_maze(10, 8, width, CellKind::DirichletObstacle, 11), 30);
    expect_matches_cholmod(dfs_maze(9, 9, width, CellKind::NeumannObstacle, 12), 30);
    expect_matches_cholmod(serpentine(48, 48, width, CellKind::DirichletObstacle), 30);
    expect_matches_cholmod(serpentine(48, 48, width, CellKind::NeumannObstacle), 30);
  }
}

TEST(Multigrid, StreetMapsMatchCholmod) {
  expect_matches_cholmod(street_map(200, 150, CellKind::DirichletObstacle, 31), 30);
  expect_matches_cholmod(street_map(200, 150, CellKind::NeumannObstacle, 32), 40);
}

TEST(Multigrid, OneDimensionalMatchesCholmod) {
  Grid chain{GridShape({1000})};
  chain[0] = CellKind::Goal;
  chain[613] = CellKind::NeumannObstacle;
  chain[900] = CellKind::DirichletObstacle;
  expect_matches_cholmod(chain);
  Grid ring{GridShape({777}, {true})};  // periodic: only the goal and the source clamp it
  ring[5] = CellKind::Goal;
  ring[400] = CellKind::Source;
  expect_matches_cholmod(ring);
}

TEST(Multigrid, ExactOnAOneDimensionalChain) {
  // Independent analytic reference: a chain of n free cells between the goal (u = 1, at x = 0)
  // and the ring (u = 0, beyond x = n): the discrete harmonic function is linear, u_k = 1 - k/(n+1).
  const Index n = 500;
  Grid g{GridShape({n + 1})};
  g[0] = CellKind::Goal;
  const Solved s = solve_mg(g);
  ASSERT_TRUE(s.report) << s.report.reason;
  for (Index k = 1; k <= n; ++k)
    EXPECT_NEAR(s.u[k - 1], 1.0 - static_cast<double>(k) / static_cast<double>(n + 1), 1e-8);
}

TEST(Multigrid, HigherDimensionsMatchCholmod) {
  expect_matches_cholmod(random_grid({9, 8, 7, 6}, {false, true, false, true}, 0.2, 13));
  expect_matches_cholmod(random_grid({5, 4, 5, 4, 3}, {true, false, false, true, false}, 0.15, 14));
  expect_matches_cholmod(random_grid({4, 4, 3, 4, 3, 4}, {}, 0.15, 15, CellKind::NeumannObstacle, 3));
}

TEST(Multigrid, SmallPeriodicExtentsMatchCholmod) {
  // Periodic extents 1 and 2 (a cell's two neighbours coincide, or are itself) and odd 3.
  expect_matches_cholmod(random_grid({24, 2, 3}, {false, true, true}, 0.1, 16));
  expect_matches_cholmod(random_grid({1, 30, 2}, {true, false, true}, 0.1, 17));
  expect_matches_cholmod(
      random_grid({3, 1, 5, 2}, {true, true, true, true}, 0.0, 18, CellKind::DirichletObstacle, 1));
  expect_matches_cholmod(random_grid({2, 2}, {true, true}, 0.0, 19, CellKind::DirichletObstacle, 1));
}

TEST(Multigrid, FloatingComponentsAreExcluded) {
  // A box of Neumann walls encloses free cells that touch no clamp: they are not unknowns.
  Grid g{GridShape({40, 30})};
  for (Index x = 10; x <= 20; ++x) g.set(std::vector<Index>{x, 10}, CellKind::NeumannObstacle);
  for (Index x = 10; x <= 20; ++x) g.set(std::vector<Index>{x, 20}, CellKind::NeumannObstacle);
  for (Index y = 10; y <= 20; ++y) g.set(std::vector<Index>{10, y}, CellKind::NeumannObstacle);
  for (Index y = 10; y <= 20; ++y) g.set(std::vector<Index>{20, y}, CellKind::NeumannObstacle);
  g.set(std::vector<Index>{3, 3}, CellKind::Goal);
  const LaplaceSystem sys = assemble_laplace(g);
  ASSERT_EQ(sys.floating_cells, 81);
  expect_matches_cholmod(g);
}

TEST(Multigrid, IterationsAreBoundedIndependentlyOfSize) {
  for (double density : {0.0, 0.2}) {
    long first = 0;
    for (Index n : {64, 128, 256, 512}) {
      Grid g = random_grid({n, n}, {}, density, 20, CellKind::DirichletObstacle, 0);
      g[n / 2 * n + n / 2] = CellKind::Goal;
      const Solved s = solve_mg(g);
      ASSERT_TRUE(s.report) << s.report.reason;
      EXPECT_LE(s.report.iterations, 16) << n << "^2, density " << density;
      if (first == 0) first = s.report.iterations;
      EXPECT_LE(s.report.iterations, first + 2) << "growth with size at " << n << "^2, density " << density;
    }
  }
}

TEST(Multigrid, MazeIterationsAreBounded) {
  // Long Neumann-walled corridors are the hard case of box aggregation: boxes of the coarse
  // levels would join corridors on both sides of a wall (see MultigridParams::max_split_boxes).
  for (Index width = 1; width <= 4; ++width)
    for (Index n : {64, 192}) {
      const Solved s = solve_mg(serpentine(n, n, width, CellKind::NeumannObstacle));
      ASSERT_TRUE(s.report) << s.report.reason;
      EXPECT_LE(s.report.iterations, 20) << n << "^2, corridor width " << width;
      const Solved d =
          solve_mg(dfs_maze(n / (width + 1), n / (width + 1), width, CellKind::NeumannObstacle, 26));
      ASSERT_TRUE(d.report) << d.report.reason;
      // Two-grid on chains of 1-D corridors: slower than the K-cycle on open space, still bounded.
      EXPECT_LE(d.report.iterations, 40) << n << "^2 random maze, corridor width " << width;
    }
}

/// Berlin_1_256 of the shared street maps with `wall` obstacles and the goal at the free cell
/// nearest the map's centre along its middle row.
Grid berlin(CellKind wall) {
  Grid g = read_movingai_map(std::string(HFGRID_MOVINGAI_DIR) + "/Berlin_1_256.map");
  g.set_obstacle_kind(wall);
  const Index w = g.shape().extent(0), mid = g.shape().extent(1) / 2;
  for (Index dx = 0; dx < w / 2; ++dx)
    for (const Index x : {w / 2 + dx, w / 2 - dx - 1})
      if (g[mid * w + x] == CellKind::Free) {
        g[mid * w + x] = CellKind::Goal;
        return g;
      }
  ADD_FAILURE() << "no free cell on the middle row";
  return g;
}

TEST(Multigrid, NeumannWallsStopTheCoarseningBeforeSplitBoxesSlowIt) {
  // With Neumann walls about 7 % of the boxes of this street map's third level join cells that
  // a wall parts; the cycle over the deeper hierarchy took 35-40 iterations to 1e-13, stopped at
  // that level about 20 (MultigridParams::max_split_boxes_noflux).
  MultigridParams p;
  p.tol = 1e-13;
  const Grid neumann = berlin(CellKind::NeumannObstacle);
  const LaplaceSystem matrix = assemble_laplace(neumann);
  const Eigen::VectorXd ref = cholmod_reference(matrix);
  for (const LaplaceForm form : {LaplaceForm::Matrix, LaplaceForm::Stencil}) {
    const LaplaceSystem sys = assemble_laplace(neumann, form);
    MultigridSolver mg(p);
    Eigen::VectorXd u;
    const SolveReport r = mg.solve(sys, u);
    ASSERT_TRUE(r) << r.reason;
    EXPECT_LE(r.iterations, 26) << (form == LaplaceForm::Matrix ? "matrix" : "stencil");
    EXPECT_EQ(mg.levels(), 3);
    EXPECT_LT(max_rel_diff(u, ref), 1e-8);
  }
  // The bound of the Dirichlet case instead: the deeper hierarchy and its slower cycle.
  MultigridParams loose = p;
  loose.max_split_boxes_noflux = loose.max_split_boxes;
  const Solved deep = solve_mg(neumann, loose);
  ASSERT_TRUE(deep.report) << deep.report.reason;
  EXPECT_GT(deep.level_count, 3);
  EXPECT_GE(deep.report.iterations, 32);
  EXPECT_LT(max_rel_diff(deep.u, ref), 1e-8);

  // Dirichlet walls clamp the cells on both sides of a wall: the stricter bound does not apply.
  const Grid dirichlet = berlin(CellKind::DirichletObstacle);
  const Solved d = solve_mg(dirichlet, p);
  const Solved d_loose = solve_mg(dirichlet, loose);
  ASSERT_TRUE(d.report) << d.report.reason;
  EXPECT_EQ(d.level_count, d_loose.level_count);
  EXPECT_EQ(d.report.iterations, d_loose.report.iterations);
  EXPECT_LT(max_rel_diff(d.u, cholmod_reference(d.system)), 1e-8);
}

TEST(Multigrid, ReportedResidualIsTheTrueResidual) {
  const Solved s = solve_mg(random_grid({80, 70}, {}, 0.2, 21));
  ASSERT_TRUE(s.report);
  const double independent = relative_residual(s.system, s.u);
  EXPECT_LE(independent, 1e-10);
  EXPECT_NEAR(s.report.residual, independent, 1e-3 * independent + 1e-18);
  EXPECT_GT(s.report.seconds, 0.0);
  EXPECT_EQ(s.report.method, "mg");
}

TEST(Multigrid, WarmStartFromTheSolutionTakesAtMostOneIteration) {
  const Grid g = random_grid({90, 60}, {true, false}, 0.2, 22);
  const LaplaceSystem sys = assemble_laplace(g);
  Eigen::VectorXd u = cholmod_reference(sys);
  MultigridSolver mg;
  const SolveReport r = mg.solve(sys, u);
  EXPECT_TRUE(r) << r.reason;
  EXPECT_LE(r.iterations, 1);
  EXPECT_LT(max_rel_diff(u, cholmod_reference(sys)), 1e-9);

  // A warm start close to the solution needs fewer iterations than a cold one.
  Eigen::VectorXd near = cholmod_reference(sys) * (1.0 + 1e-6);
  const SolveReport warm = mg.solve(sys, near);
  Eigen::VectorXd cold;
  const SolveReport from_zero = mg.solve(sys, cold);
  EXPECT_TRUE(warm);
  EXPECT_LT(warm.iterations, from_zero.iterations);

  // A u of another size is a cold start, whatever it holds: the same iterations, the same answer.
  Eigen::VectorXd other = Eigen::VectorXd::Constant(sys.unknowns() + 3, std::nan(""));
  const SolveReport from_other = mg.solve(sys, other);
  EXPECT_TRUE(from_other) << from_other.reason;
  EXPECT_EQ(from_other.iterations, from_zero.iterations);
  ASSERT_EQ(other.size(), sys.unknowns());
  EXPECT_EQ((other - cold).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_LT(max_rel_diff(other, cholmod_reference(sys)), 1e-8);
}

TEST(Multigrid, GridSolveWarmStartsAndTrivialGrids) {
  const Grid g = random_grid({90, 60}, {true, false}, 0.2, 22, CellKind::NeumannObstacle, 3);
  const LaplaceSystem sys = assemble_laplace(g);
  const Eigen::VectorXd ref = cholmod_reference(sys);
  const std::vector<double> exact = scatter_field(g, sys, ref);
  MultigridSolver mg;
  std::vector<double> cold;
  const SolveReport from_zero = mg.solve(g, cold);
  ASSERT_TRUE(from_zero) << from_zero.reason;
  // The exact field as the warm start (1 on its goals): at most one iteration, the same field.
  std::vector<double> warm = exact;
  const SolveReport r = mg.solve(g, warm);
  EXPECT_TRUE(r) << r.reason;
  EXPECT_LE(r.iterations, 1);
  double diff = 0.0;
  for (std::size_t c = 0; c < warm.size(); ++c) diff = std::max(diff, std::abs(warm[c] - exact[c]));
  EXPECT_LT(diff, 1e-9);
  // Nonsense off the unknowns (obstacles, goals, floating cells) does not reach the answer.
  std::vector<double> dirty = exact;
  for (Index c = 0; c < g.size(); ++c)
    if (sys.unknown_of_cell[static_cast<std::size_t>(c)] < 0) dirty[static_cast<std::size_t>(c)] = 1e30;
  const SolveReport d = mg.solve(g, dirty);
  EXPECT_TRUE(d) << d.reason;
  EXPECT_LE(d.iterations, 1);
  EXPECT_EQ(dirty, warm);
  // A field of another size is a cold start.
  std::vector<double> other(7, std::nan(""));
  const SolveReport o = mg.solve(g, other);
  EXPECT_EQ(o.iterations, from_zero.iterations);
  EXPECT_EQ(other, cold);
  // A non-finite warm start is reported, not iterated on.
  std::vector<double> bad = exact;
  bad[static_cast<std::size_t>(sys.cell_of_unknown[5])] = std::nan("");
  EXPECT_EQ(mg.solve(g, bad).status, SolveStatus::NumericalFailure);

  // No goal: b = 0 and u = 0 everywhere (a warm start's values are dropped).
  Grid no_goal{GridShape({20, 20})};
  std::vector<double> u(400, 0.3);
  const SolveReport z = mg.solve(no_goal, u);
  EXPECT_TRUE(z);
  EXPECT_EQ(z.reason, "zero right-hand side");
  EXPECT_EQ(u, std::vector<double>(400, 0.0));
  // No unknowns: 1 on the goals, 0 on the obstacles.
  Grid blocked{GridShape({5, 5}), CellKind::DirichletObstacle};
  blocked[7] = CellKind::Goal;
  std::vector<double> v;
  const SolveReport e = mg.solve(blocked, v);
  EXPECT_TRUE(e);
  EXPECT_EQ(e.reason, "no unknowns");
  ASSERT_EQ(v.size(), 25u);
  for (std::size_t c = 0; c < 25; ++c) EXPECT_EQ(v[c], c == 7 ? 1.0 : 0.0) << c;
  // One unknown beside a goal on a 1 x 1 x 2 grid: u = 1/6, or 1/2 with the extent-1 axes
  // periodic (eq. (3); TrivialSystems).
  for (const bool periodic : {false, true}) {
    Grid pair{GridShape({1, 1, 2}, {periodic, periodic, false})};
    pair[0] = CellKind::Goal;
    std::vector<double> x;
    const SolveReport one = mg.solve(pair, x);
    EXPECT_TRUE(one) << one.reason;
    ASSERT_EQ(x.size(), 2u);
    EXPECT_EQ(x[0], 1.0);
    EXPECT_NEAR(x[1], periodic ? 0.5 : 1.0 / 6.0, 1e-12);
  }
}

TEST(Multigrid, OneSolverObjectServesDifferentGrids) {
  // The solver keeps its buffers between solves: grids of other sizes, dimensions and kinds must
  // not see stale data.
  MultigridParams p;
  p.tol = 1e-12;
  MultigridSolver mg(p);
  const std::vector<Grid> grids = {random_grid({40, 30, 20}, {false, true, false}, 0.2, 27),
                                   random_grid({150, 120}, {}, 0.2, 28),
                                   serpentine(64, 64, 2, CellKind::NeumannObstacle),
                                   random_grid({30, 20}, {true, true}, 0.1, 29, CellKind::NeumannObstacle, 2),
                                   random_grid({150, 120}, {}, 0.3, 30)};
  for (const Grid& g : grids) {
    const LaplaceSystem sys = assemble_laplace(g);
    Eigen::VectorXd u;
    const SolveReport r = mg.solve(sys, u);
    ASSERT_TRUE(r) << g.shape().to_string() << ": " << r.reason;
    EXPECT_LT(max_rel_diff(u, cholmod_reference(sys)), 1e-8) << g.shape().to_string();
    // and the same object straight from the grid, between the assembled solves
    std::vector<double> field;
    ASSERT_TRUE(mg.solve(g, field)) << g.shape().to_string();
    const std::vector<double> want = scatter_field(g, sys, u);
    double diff = 0.0;
    for (std::size_t c = 0; c < field.size(); ++c) diff = std::max(diff, std::abs(field[c] - want[c]));
    EXPECT_LT(diff, 1e-8 * u.cwiseAbs().maxCoeff()) << g.shape().to_string();
  }
}

TEST(Multigrid, IterationLimitIsReported) {
  const Grid g = random_grid({64, 64}, {}, 0.2, 23);
  SolverParams params;
  params.max_iter = 1;
  auto solver = make_solver(Method::Multigrid, params);
  EXPECT_EQ(solver->name(), "mg");
  const LaplaceSystem sys = assemble_laplace(g);
  Eigen::VectorXd u;
  const SolveReport r = solver->solve(sys, u);
  EXPECT_EQ(r.status, SolveStatus::MaxIterations);
  EXPECT_FALSE(r);
  EXPECT_EQ(r.iterations, 1);
  EXPECT_GT(r.residual, 1e-10);
  EXPECT_NEAR(r.residual, relative_residual(sys, u), 1e-6 * r.residual);
  EXPECT_FALSE(r.reason.empty());
}

TEST(Multigrid, UnreachableToleranceStagnates) {
  // Round-off puts a floor near 1e-16 under the residual: 1e-19 cannot be met, and the solver
  // must say so rather than loop or claim convergence.
  MultigridParams p;
  p.tol = 1e-19;
  const Solved s = solve_mg(random_grid({60, 50}, {}, 0.2, 24), p);
  EXPECT_EQ(s.report.status, SolveStatus::Stagnated) << s.report.reason;
  EXPECT_LT(s.report.iterations, p.max_iter);
  EXPECT_LT(relative_residual(s.system, s.u), 1e-13);
}

TEST(Multigrid, ThreadCountDoesNotChangeTheAnswer) {
  // 120 000 cells: the fine level runs its kernels in parallel (kParallelCells = 65 536).
  const Grid g = random_grid({400, 300}, {false, true}, 0.2, 25);
  MultigridParams one;
  one.threads = 1;
  MultigridParams two;
  two.threads = 2;
  const Solved a = solve_mg(g, one), b = solve_mg(g, two);
  ASSERT_TRUE(a.report);
  ASSERT_TRUE(b.report);
  EXPECT_LT(max_rel_diff(a.u, b.u), 1e-9);
}

TEST(Multigrid, TrivialSystems) {
  Grid no_goal{GridShape({20, 20})};  // b = 0: the solution is u = 0 (phi = 1 everywhere)
  const LaplaceSystem sys = assemble_laplace(no_goal);
  Eigen::VectorXd u = Eigen::VectorXd::Constant(sys.unknowns(), 0.3);
  MultigridSolver mg;
  const SolveReport r = mg.solve(sys, u);
  EXPECT_TRUE(r);
  EXPECT_EQ(u.cwiseAbs().maxCoeff(), 0.0);

  Grid all_blocked{GridShape({5, 5}), CellKind::DirichletObstacle};
  const LaplaceSystem empty = assemble_laplace(all_blocked);
  Eigen::VectorXd v;
  EXPECT_TRUE(mg.solve(empty, v));
  EXPECT_EQ(v.size(), 0);

  // One unknown beside a goal: on a 1 x 1 x 2 grid its other five faces are the ring, u = 1/6
  // (eq. (3): 6 u = 1); with the two extent-1 axes periodic those four faces link the cell to
  // itself and carry nothing, u = 1/2.
  for (const bool periodic : {false, true}) {
    Grid pair{GridShape({1, 1, 2}, {periodic, periodic, false})};
    pair[0] = CellKind::Goal;
    const LaplaceSystem ps = assemble_laplace(pair);
    ASSERT_EQ(ps.unknowns(), 1);
    Eigen::VectorXd x;
    const SolveReport one = mg.solve(ps, x);
    EXPECT_TRUE(one) << one.reason;
    EXPECT_NEAR(x[0], periodic ? 0.5 : 1.0 / 6.0, 1e-12);
  }

  Grid single{GridShape({1})};  // a lone goal: no unknowns
  single[0] = CellKind::Goal;
  Eigen::VectorXd w;
  EXPECT_TRUE(mg.solve(assemble_laplace(single), w));
}

TEST(Multigrid, BadParametersAndSystemsAreRejected) {
  MultigridParams p;
  p.tol = 0.0;
  EXPECT_THROW(MultigridSolver{p}, InputError);
  p = {};
  p.pre_smooth = 0;
  p.post_smooth = 0;
  EXPECT_THROW(MultigridSolver{p}, InputError);
  SolverParams sp;
  sp.max_iter = -1;
  EXPECT_THROW(make_solver(Method::Multigrid, sp), InputError);

  // A matrix entry between cells that are not grid neighbours is not a grid stencil.
  Grid g{GridShape({10, 10})};
  g[0] = CellKind::Goal;
  LaplaceSystem sys = assemble_laplace(g);
  sys.a.coeffRef(0, 50) = -0.5;
  sys.a.coeffRef(50, 0) = -0.5;
  Eigen::VectorXd u;
  MultigridSolver mg;
  EXPECT_THROW(mg.solve(sys, u), InputError);

  // A system whose sizes do not match its grid.
  LaplaceSystem bad = assemble_laplace(g);
  bad.b.resize(3);
  EXPECT_THROW(mg.solve(bad, u), InputError);
}

// ---- the parts shared with the emulator's W-cycle (multigrid_parts.h) ----

using multigrid::uz;

/// A weighted stencil on a level: link weights in [0.5, 1.5] where the +1 neighbour exists, a
/// clamp term in [0, 0.2], d = clamp + the incident links.
struct TestStencil {
  std::vector<std::vector<float>> w;
  std::vector<float> clamp, d, dinv;
  multigrid::WeightStencil view() const {
    multigrid::WeightStencil st{d.data(), dinv.data(), {}};
    for (std::size_t a = 0; a < w.size(); ++a) st.w[a] = w[a].data();
    return st;
  }
};

/// The +1 neighbour of cell c along a (wrapping on a periodic axis), or -1.
Index plus_neighbour(const multigrid::LevelLines& lv, Index c, int a) {
  const Index ea = lv.e[uz(a)], sa = lv.s[uz(a)], xa = (c / sa) % ea;
  if (xa + 1 < ea) return c + sa;
  return lv.per[uz(a)] && ea > 1 ? c - (ea - 1) * sa : -1;
}

/// Sets d = clamp + the weights of the links at each cell (from the cell coordinates) and dinv.
void finish_stencil(const multigrid::LevelLines& lv, TestStencil& t) {
  std::vector<double> d(t.clamp.begin(), t.clamp.end());
  for (Index c = 0; c < lv.cells; ++c)
    for (int a = 0; a < lv.n; ++a) {
      const Index nb = plus_neighbour(lv, c, a);
      if (nb < 0) continue;
      d[uz(c)] += t.w[uz(a)][uz(c)];
      d[uz(nb)] += t.w[uz(a)][uz(c)];
    }
  t.d.assign(d.begin(), d.end());
  t.dinv.resize(t.d.size());
  for (std::size_t k = 0; k < t.d.size(); ++k) t.dinv[k] = 1.0f / t.d[k];
}

TestStencil random_stencil(const multigrid::LevelLines& lv, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> weight(0.5f, 1.5f), clamp(0.0f, 0.2f);
  TestStencil t;
  t.w.assign(uz(lv.n), std::vector<float>(uz(lv.cells), 0.0f));
  t.clamp.resize(uz(lv.cells));
  for (Index c = 0; c < lv.cells; ++c) {
    t.clamp[uz(c)] = clamp(rng);
    for (int a = 0; a < lv.n; ++a)
      if (plus_neighbour(lv, c, a) >= 0) t.w[uz(a)][uz(c)] = weight(rng);
  }
  finish_stencil(lv, t);
  return t;
}

/// The matrix of a stencil, with the neighbours from the cell coordinates.
Eigen::MatrixXd dense_of(const multigrid::LevelLines& lv, const TestStencil& t) {
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(lv.cells, lv.cells);
  for (Index c = 0; c < lv.cells; ++c) {
    m(c, c) += t.d[uz(c)];
    for (int a = 0; a < lv.n; ++a) {
      const Index nb = plus_neighbour(lv, c, a);
      if (nb < 0) continue;
      m(c, nb) -= t.w[uz(a)][uz(c)];
      m(nb, c) -= t.w[uz(a)][uz(c)];
    }
  }
  return m;
}

struct PartsCase {
  std::vector<Index> e;
  std::vector<bool> per;
};
const PartsCase kPartsCases[] = {{{8, 6}, {false, false}},
                                 {{7, 6}, {true, false}},  // odd periodic x: no red-black colouring
                                 {{6, 5}, {false, true}},  // odd periodic y: a seam line
                                 {{5, 4, 3}, {false, true, true}},
                                 {{4, 2}, {true, true}}};  // extent-2 periodic: two links per pair

multigrid::LevelLines lines_of(const PartsCase& pc, multigrid::SeamOrder order) {
  std::array<Index, kMaxDims> e{};
  std::array<bool, kMaxDims> per{};
  for (std::size_t a = 0; a < pc.e.size(); ++a) e[a] = pc.e[a], per[a] = pc.per[a];
  multigrid::LevelLines lv;
  lv.init(static_cast<int>(pc.e.size()), e, per, order);
  return lv;
}

// The aggregated coarse stencil is P^T A P for piecewise-constant P over the 2^n boxes (Galerkin),
// and the coarsest solve inverts its matrix.
TEST(MultigridParts, AggregationIsGalerkinAndTheCoarsestSolveInverts) {
  unsigned seed = 1;
  for (const PartsCase& pc : kPartsCases) {
    multigrid::LevelLines f = lines_of(pc, multigrid::SeamOrder::SeamLines), c;
    multigrid::coarsen_lines(f, c, multigrid::SeamOrder::SeamLines);
    const TestStencil tf = random_stencil(f, seed++);
    TestStencil tc;
    tc.w.assign(uz(c.n), std::vector<float>(uz(c.cells), 0.0f));
    tc.clamp.assign(uz(c.cells), 0.0f);
    std::array<float*, kMaxDims> cw{};
    for (int a = 0; a < c.n; ++a) cw[uz(a)] = tc.w[uz(a)].data();
    multigrid::aggregate_links(
        f, c, 1, [](Index) { return true; }, [&](int a, Index fc) { return tf.w[uz(a)][uz(fc)]; },
        [&](Index fc, Index cc) { tc.clamp[uz(cc)] += tf.clamp[uz(fc)]; }, cw);
    finish_stencil(c, tc);

    Eigen::MatrixXd p = Eigen::MatrixXd::Zero(f.cells, c.cells);
    for (Index fc = 0; fc < f.cells; ++fc) {
      Index cc = 0;
      for (int a = 0; a < f.n; ++a) cc += (fc / f.s[uz(a)]) % f.e[uz(a)] / 2 * c.s[uz(a)];
      p(fc, cc) = 1.0;
      EXPECT_EQ(f.parent_base[uz(fc / f.e0)] + fc % f.e0 / 2, cc);  // the line maps agree
    }
    const Eigen::MatrixXd galerkin = p.transpose() * dense_of(f, tf) * p, coarse = dense_of(c, tc);
    EXPECT_LE((galerkin - coarse).cwiseAbs().maxCoeff(), 1e-5 * galerkin.cwiseAbs().maxCoeff())
        << f.cells << " fine cells";

    multigrid::CoarsestSolve solve;
    ASSERT_TRUE(solve.factor(
        c, [&](Index k) { return double(tc.d[uz(k)]); },
        [&](int a, Index k) { return double(tc.w[uz(a)][uz(k)]); }));
    std::vector<float> b(uz(c.cells)), x(uz(c.cells));
    for (Index k = 0; k < c.cells; ++k) b[uz(k)] = static_cast<float>(k % 3) - 1.0f;
    solve.solve(b.data(), x.data());
    const Eigen::VectorXd r = coarse * Eigen::Map<Eigen::VectorXf>(x.data(), c.cells).cast<double>() -
                              Eigen::Map<Eigen::VectorXf>(b.data(), c.cells).cast<double>();
    EXPECT_LE(r.cwiseAbs().maxCoeff(), 1e-5);
  }
}

// Above 512 active cells the coarsest level is factored sparsely (CHOLMOD's simplicial LDL'):
// on 40 x 30 and 17 x 11 x 9 levels, periodic axes included, with a block of inactive cells
// (diagonal 0, left out and returned as 0), the solve agrees with a dense LDL' of the same matrix
// (Eigen), and an indefinite level is refused.
TEST(MultigridParts, SparseCoarsestSolveMatchesADenseFactorAndRefusesAnIndefiniteLevel) {
  // 1 150 and 1 633 active cells: Eigen's SimplicialLDLT; 2 158: CHOLMOD (above 2 048)
  const PartsCase cases[] = {
      {{40, 30}, {false, true}}, {{17, 11, 9}, {true, false, false}}, {{48, 46}, {false, false}}};
  unsigned seed = 41;
  for (const PartsCase& pc : cases) {
    const multigrid::LevelLines lv = lines_of(pc, multigrid::SeamOrder::SeamLines);
    TestStencil t = random_stencil(lv, seed++);
    // cells 0 .. 49 inactive: no links, no clamp, diagonal 0
    auto inactive = [](Index c) { return c < 50; };
    for (Index c = 0; c < lv.cells; ++c)
      for (int a = 0; a < lv.n; ++a) {
        const Index nb = plus_neighbour(lv, c, a);
        if (inactive(c) || (nb >= 0 && inactive(nb))) t.w[uz(a)][uz(c)] = 0.0f;
      }
    for (Index c = 0; c < 50; ++c) t.clamp[uz(c)] = 0.0f;
    finish_stencil(lv, t);
    auto factor = [&](multigrid::CoarsestSolve& s) {
      return s.factor(
          lv, [&](Index k) { return double(t.d[uz(k)]); },
          [&](int a, Index k) { return double(t.w[uz(a)][uz(k)]); });
    };
    multigrid::CoarsestSolve solve;
    ASSERT_TRUE(factor(solve)) << lv.cells << " cells";
    std::mt19937_64 rng(seed++);
    std::uniform_real_distribution<float> val(-1.0f, 1.0f);
    std::vector<float> b(uz(lv.cells)), x(uz(lv.cells), 7.0f);
    for (Index k = 0; k < lv.cells; ++k) b[uz(k)] = inactive(k) ? 0.0f : val(rng);
    solve.solve(b.data(), x.data());
    const Index m = lv.cells - 50;
    const Eigen::MatrixXd mat = dense_of(lv, t).bottomRightCorner(m, m);
    const Eigen::VectorXd ref = mat.llt().solve(Eigen::Map<Eigen::VectorXf>(b.data() + 50, m).cast<double>());
    double err = 0.0;
    for (Index k = 0; k < m; ++k) err = std::max(err, std::fabs(double(x[uz(50 + k)]) - ref[k]));
    EXPECT_LE(err, 1e-5 * ref.cwiseAbs().maxCoeff()) << lv.cells << " cells";
    for (Index c = 0; c < 50; ++c) EXPECT_EQ(x[uz(c)], 0.0f) << "inactive cell " << c;

    // one cell's clamp term negative, its diagonal 1e-3: the 2 x 2 block of that cell and a
    // neighbour (weight w >= 0.5, diagonal <= 9.2) has the determinant 1e-3 d_j - w^2 < 0, so the
    // matrix is indefinite
    const Index mid = lv.cells / 2;
    t.clamp[uz(mid)] = 0.0f;
    finish_stencil(lv, t);
    t.clamp[uz(mid)] = 1e-3f - t.d[uz(mid)];
    finish_stencil(lv, t);
    multigrid::CoarsestSolve indefinite;
    EXPECT_FALSE(factor(indefinite)) << lv.cells << " cells";
  }
}

// or_range ORs the flags of every index, serially and in an OpenMP team (the multigrid's checks of
// a stencil line by line raise flags this way).
TEST(ParallelFor, OrRangeIsTheOrOfTheFlagsOfEveryIndex) {
  for (int threads : {1, 2, 3})
    for (bool parallel : {false, true}) {
      // bit 0 at the indices 5, 102, 199, ...; bit 2 at 617 alone; bit 3 nowhere
      const unsigned flags = or_range(1000, threads, parallel, [](Index k) {
        return (k % 97 == 5 ? 1u : 0u) | (k == 617 ? 4u : 0u) | (k > 1000 ? 8u : 0u);
      });
      EXPECT_EQ(flags, 5u) << threads << " threads, parallel " << parallel;
      EXPECT_EQ(or_range(999, threads, parallel, [](Index k) { return k == 999 ? 1u : 0u; }), 0u);
      EXPECT_EQ(or_range(0, threads, parallel, [](Index) { return 1u; }), 0u);
    }
}

/// B u: the smoother forward from x = 0, then backward (multigrid_parts.h, gauss_seidel).
std::vector<float> smoother(const multigrid::LevelLines& lv, const TestStencil& t,
                            const std::vector<float>& u) {
  std::vector<float> x(u.size(), 0.0f);
  multigrid::gauss_seidel(lv, t.view(), 1, u.data(), x.data(), true, true);
  multigrid::gauss_seidel(lv, t.view(), 1, u.data(), x.data(), false, false);
  return x;
}

double dot(const std::vector<float>& a, const std::vector<float>& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += double(a[i]) * double(b[i]);
  return s;
}

// The backward sweep is the adjoint of the forward one, so the smoother pair is a symmetric
// operator (<B u, v> = <u, B v>), which the emulator's PCG needs: always with
// SeamOrder::WholeLevel, and with SeamLines wherever x is not an odd periodic axis.
TEST(MultigridParts, SmootherPairIsSymmetric) {
  unsigned seed = 11;
  for (const PartsCase& pc : kPartsCases)
    for (multigrid::SeamOrder order : {multigrid::SeamOrder::WholeLevel, multigrid::SeamOrder::SeamLines}) {
      if (order == multigrid::SeamOrder::SeamLines && pc.per[0] && pc.e[0] % 2 == 1) continue;
      const multigrid::LevelLines lv = lines_of(pc, order);
      const TestStencil t = random_stencil(lv, seed++);
      std::mt19937_64 rng(seed++);
      std::uniform_real_distribution<float> val(-1.0f, 1.0f);
      std::vector<float> u(uz(lv.cells)), v(uz(lv.cells));
      for (Index k = 0; k < lv.cells; ++k) u[uz(k)] = val(rng), v[uz(k)] = val(rng);
      const double buv = dot(smoother(lv, t, u), v), ubv = dot(u, smoother(lv, t, v));
      EXPECT_NEAR(buv, ubv, 1e-5 * (std::fabs(buv) + std::fabs(ubv))) << lv.cells << " cells";
    }
}

// lagged_pair's contract: first() and second() once on every line, and first(t) before second(m)
// whenever |t - m| <= lag, on one thread and on several (each thread a block of lines).
TEST(MultigridParts, LaggedPairRunsFirstBeforeEverySecondWithinTheLag) {
  for (const int threads : {1, 2, 3})
    for (const Index lines : {Index{1}, Index{5}, Index{64}, Index{1000}})
      for (const Index lag : {Index{0}, Index{1}, Index{7}}) {
        std::atomic<long> clock{0};
        std::vector<long> t_first(uz(lines), -1), t_second(uz(lines), -1);
        std::atomic<int> repeats{0};
        multigrid::lagged_pair(
            lines, lag, threads, true,
            [&](Index t) {
              if (t_first[uz(t)] >= 0) ++repeats;
              t_first[uz(t)] = clock++;
            },
            [&](Index m) {
              if (t_second[uz(m)] >= 0) ++repeats;
              t_second[uz(m)] = clock++;
            });
        EXPECT_EQ(repeats.load(), 0);
        for (Index m = 0; m < lines; ++m) {
          ASSERT_GE(t_second[uz(m)], 0) << "line " << m << " never got its second colour";
          for (Index t = std::max<Index>(0, m - lag); t <= std::min(lines - 1, m + lag); ++t)
            EXPECT_LT(t_first[uz(t)], t_second[uz(m)])
                << "first(" << t << ") after second(" << m << "), lag " << lag << ", " << lines << " lines, "
                << threads << " threads";
        }
      }
}

/// One red-black Gauss-Seidel sweep cell by cell from the matrix (an independent reference): the
/// cells whose coordinate sum has the parity `first` from the current x, then the others.
std::vector<float> rb_sweep_reference(const multigrid::LevelLines& lv, const Eigen::MatrixXd& m,
                                      const std::vector<float>& b, std::vector<float> x, int first) {
  for (const int colour : {first, 1 - first})
    for (Index c = 0; c < lv.cells; ++c) {
      Index parity = 0;
      for (int a = 0; a < lv.n; ++a) parity += (c / lv.s[uz(a)]) % lv.e[uz(a)];
      if ((parity & 1) != colour) continue;
      double r = b[uz(c)];
      for (Index k = 0; k < lv.cells; ++k)
        if (k != c) r -= m(c, k) * x[uz(k)];
      x[uz(c)] = static_cast<float>(r / m(c, c));
    }
  return x;
}

// The smoother's sweeps (both colours in one lagged pass over the lines wherever no axis >= 1 is
// periodic) against the cell-by-cell red-black reference, forward and backward, and the first
// half sweep from a zero guess, on 1-D, 2-D and 3-D levels. The lines of 37 and 36 cells take the
// vectorised blend of eight cells at a time (multigrid_parts.h, blend_colour) with a remainder,
// in both colours, with and without the wrap of a periodic x axis (odd: its two ends share a
// colour).
TEST(MultigridParts, SweepsMatchTheCellByCellRedBlackSweep) {
  const PartsCase cases[] = {{{9, 7}, {false, false}},
                             {{8, 6, 5}, {false, false, false}},
                             {{7, 6}, {true, false}},
                             {{37, 5}, {false, false}},
                             {{37, 4}, {true, false}},
                             {{36, 3}, {true, false}},
                             {{19, 4, 3}, {false, false, false}},
                             {{41}, {false}}};
  unsigned seed = 31;
  for (const PartsCase& pc : cases) {
    const multigrid::LevelLines lv = lines_of(pc, multigrid::SeamOrder::SeamLines);
    ASSERT_TRUE(lv.seq_lines.empty());
    const TestStencil t = random_stencil(lv, seed++);
    const Eigen::MatrixXd m = dense_of(lv, t);
    std::mt19937_64 rng(seed++);
    std::uniform_real_distribution<float> val(-1.0f, 1.0f);
    std::vector<float> b(uz(lv.cells)), x0(uz(lv.cells));
    for (Index k = 0; k < lv.cells; ++k) b[uz(k)] = val(rng), x0[uz(k)] = val(rng);
    for (const bool forward : {true, false}) {
      std::vector<float> x = x0;
      multigrid::gauss_seidel(lv, t.view(), 1, b.data(), x.data(), forward, false);
      // an odd periodic x axis: its two line ends share a colour, the last one updated after
      // the first (multigrid_parts.h, gs_line); the reference sweeps cells in order, the same
      const std::vector<float> ref = rb_sweep_reference(lv, m, b, x0, forward ? 0 : 1);
      for (Index k = 0; k < lv.cells; ++k)
        EXPECT_NEAR(x[uz(k)], ref[uz(k)], 2e-6f * (1.0f + std::fabs(ref[uz(k)])))
            << "cell " << k << " of " << lv.cells << (forward ? " forward" : " backward");
    }
    // from a zero guess: x holds values that the sweep must not read
    std::vector<float> x(uz(lv.cells), 1e3f);
    multigrid::gauss_seidel(lv, t.view(), 1, b.data(), x.data(), true, true);
    const std::vector<float> ref = rb_sweep_reference(lv, m, b, std::vector<float>(uz(lv.cells), 0.0f), 0);
    for (Index k = 0; k < lv.cells; ++k)
      EXPECT_NEAR(x[uz(k)], ref[uz(k)], 2e-6f * (1.0f + std::fabs(ref[uz(k)])))
          << "cell " << k << " of " << lv.cells << " from a zero guess";
  }
}

#if defined(_OPENMP) && defined(__linux__)
// spread_team moves each worker of a new team once and leaves it unbound: every thread of the
// team has the whole affinity mask afterwards (a worker left on the one CPU it was moved to would
// have a mask of one CPU), and a second call for the same team size does nothing.
TEST(ParallelFor, PlacingATeamMovesItsWorkersWithoutBindingThem) {
  cpu_set_t whole;
  CPU_ZERO(&whole);
  ASSERT_EQ(sched_getaffinity(0, sizeof whole, &whole), 0);
  if (CPU_COUNT(&whole) < 2 || omp_get_proc_bind() != omp_proc_bind_false)
    GTEST_SKIP() << "needs two CPUs and unbound OpenMP threads";
  std::vector<int> cpus_of(2, -1);
  std::vector<bool> whole_mask(2, false);
  int spread_after = 0;
  // a new thread: its own OpenMP team, not yet placed by the tests before this one
  std::thread master([&] {
    spread_team(2);
    spread_after = detail::spread_threads;
#pragma omp parallel num_threads(2)
    {
      const int t = omp_get_thread_num();
      cpu_set_t mine;
      CPU_ZERO(&mine);
      if (t < 2 && sched_getaffinity(0, sizeof mine, &mine) == 0) {
        whole_mask[static_cast<std::size_t>(t)] = CPU_EQUAL(&mine, &whole);
        cpus_of[static_cast<std::size_t>(t)] = sched_getcpu();
      }
    }
  });
  master.join();
  EXPECT_EQ(spread_after, 2);
  EXPECT_TRUE(whole_mask[0]);
  EXPECT_TRUE(whole_mask[1]) << "the worker was left bound to the CPU it was moved to";
  EXPECT_GE(cpus_of[1], 0);
}
#endif

#if defined(__linux__)
// spread_async: the future carries the result and the failure; the new thread starts on a CPU
// other than its creator's and keeps its whole affinity mask.
TEST(SpreadAsync, MovesOffItsCreatorsCpuUnboundAndPassesResultsAndErrors) {
  cpu_set_t whole;
  CPU_ZERO(&whole);
  ASSERT_EQ(sched_getaffinity(0, sizeof whole, &whole), 0);
  // the result and a failure come back through the future
  EXPECT_EQ(spread_async([] { return 42; }).get(), 42);
  auto failing = spread_async([]() -> int { throw InputError("from the thread"); });
  EXPECT_THROW(failing.get(), InputError);
  if (CPU_COUNT(&whole) < 2) GTEST_SKIP() << "needs two CPUs";
  // leave_cpu moves the calling thread at once (a running thread is not otherwise migrated
  // within microseconds; 9 of 10 allow for the load balancer moving it back in between), and
  // leaves it unbound; the thread spread_async starts runs elsewhere and keeps the whole mask.
  int moved = 0, bound = 0, elsewhere = 0;
  auto unbound = [&whole] {
    cpu_set_t mine;
    CPU_ZERO(&mine);
    return sched_getaffinity(0, sizeof mine, &mine) == 0 && CPU_EQUAL(&mine, &whole);
  };
  for (int k = 0; k < 10; ++k) {
    const int before = sched_getcpu();
    detail::leave_cpu(before);
    moved += sched_getcpu() != before ? 1 : 0;
    bound += unbound() ? 0 : 1;
    const int creator = sched_getcpu();
    const auto [cpu, whole_mask] = spread_async([&] { return std::pair{sched_getcpu(), unbound()}; }).get();
    elsewhere += cpu != creator ? 1 : 0;
    bound += whole_mask ? 0 : 1;
  }
  EXPECT_GE(moved, 9);
  EXPECT_GE(elsewhere, 9);
  EXPECT_EQ(bound, 0) << "the thread was left bound to the CPU it was moved to";
}
#endif

}  // namespace
}  // namespace hfgrid
