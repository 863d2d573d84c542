// Streamlines and path queries: goals, completeness against BFS, blocked cells against an
// independent separating-axis test, periodic wrap, plateau escapes, fields read from files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "expect_error.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/map_generator.h"
#include "hfgrid/core/npy.h"
#include "hfgrid/planner/planner.h"
#include "private_temp.h"
#include "test_planner_helpers.h"

namespace hfgrid {
namespace {

Coord xy(Index x, Index y) { return {x, y}; }

std::string tmp_path(const std::string& name) { return (test::process_temp_dir() / name).string(); }

void expect_good_path(const Grid& g, const PlanResult& r, const std::string& what) {
  ASSERT_TRUE(r.reached) << what << ": " << r.reason;
  EXPECT_TRUE(test::ends_in_goal(g, r.path)) << what;
  EXPECT_EQ(test::first_blocked_crossing(g, r.path), "") << what;
}

TEST(Planner, ReachabilityEqualsBfsOnRandomMapsAndEveryReachableStartArrives) {
  int unreachable = 0, reachable = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    Grid g = generate_random({36, 30}, 0.38, seed);  // disconnected regions at this density
    if (seed % 3 == 0) g.shape().set_periodic(0, true);
    Planner pl;
    pl.set_grid(g);
    std::mt19937_64 rng(seed);
    std::vector<Coord> goals;
    while (goals.size() < 2) {
      const Index c = static_cast<Index>(rng() % static_cast<std::uint64_t>(g.size()));
      if (g[c] == CellKind::Free) goals.push_back(g.shape().coord(c));
    }
    pl.set_goals(goals);
    const std::vector<char> ref = test::bfs_reaches_goal(pl.grid());
    const double ks[] = {1.0, 0.5, 0.0};
    pl.set_boundary(BoundaryMix::Mixed, ks[seed % 3]);
    pl.compute_field();
    for (Index c = 0; c < g.size(); ++c) {
      if (pl.grid()[c] != CellKind::Free) continue;
      const PlanResult r = pl.plan(g.shape().coord(c));
      ASSERT_EQ(r.reachable, ref[static_cast<std::size_t>(c)] != 0) << "seed " << seed << " cell " << c;
      if (!r.reachable) {
        ++unreachable;
        EXPECT_FALSE(r.reached);
        EXPECT_NE(r.reason.find("no goal"), std::string::npos);
        continue;
      }
      ++reachable;
      expect_good_path(pl.grid(), r, "seed " + std::to_string(seed) + " cell " + std::to_string(c));
    }
  }
  EXPECT_GT(unreachable, 100);  // the maps do have disconnected regions
  EXPECT_GT(reachable, 1000);
}

// The free components are labelled once per grid; each set_goals only marks the components that
// hold a goal. Goals moved from region to region (and a map that ships goals of its own) keep the
// reachability equal to a breadth-first search of the grid with those goals.
TEST(Planner, GoalsMovedBetweenRegionsKeepReachabilityEqualToBfs) {
  Grid g = generate_random({40, 32}, 0.4, 7);
  std::mt19937_64 rng(7);
  auto free_cell = [&](const Grid& grid) {
    for (;;) {
      const Index c = static_cast<Index>(rng() % static_cast<std::uint64_t>(grid.size()));
      if (grid[c] == CellKind::Free) return c;
    }
  };
  g[free_cell(g)] = CellKind::Goal;  // the map's own goal, replaced by set_goals
  Planner pl;
  pl.set_grid(g);
  int regions_changed = 0;
  std::vector<char> before;
  for (int round = 0; round < 12; ++round) {
    pl.set_goals({g.shape().coord(free_cell(g)), g.shape().coord(free_cell(g))});
    const std::vector<char> ref = test::bfs_reaches_goal(pl.grid());
    for (Index c = 0; c < g.size(); ++c) {
      if (is_blocked(pl.grid()[c])) continue;
      ASSERT_EQ(pl.reachable(c), ref[static_cast<std::size_t>(c)] != 0) << "round " << round << " cell " << c;
    }
    if (!before.empty() && before != ref) ++regions_changed;
    before = ref;
  }
  EXPECT_GT(regions_changed, 3);  // the goals did move between regions
}

TEST(Planner, SeveralGoalsAndGoalsInObstacles) {
  Grid g{GridShape({30, 20})};
  for (Index y = 0; y < 20; ++y) g.set(xy(15, y), CellKind::DirichletObstacle);  // two halves
  Planner pl;
  pl.set_grid(g);
  const auto warnings = pl.set_goals({xy(2, 2), xy(27, 17), xy(15, 5)});
  ASSERT_EQ(warnings.size(), 1u);  // (15,5) is in the wall: dropped
  EXPECT_NE(warnings[0].find("15,5"), std::string::npos);
  pl.compute_field();
  for (const Coord& s : {xy(10, 15), xy(20, 3)}) {
    const PlanResult r = pl.plan(s);
    expect_good_path(pl.grid(), r, format_coord(s));
  }
  EXPECT_THROW(pl.set_goals({xy(15, 1)}), InputError);  // no goal remains
  EXPECT_THROW(pl.set_goals({xy(30, 1)}), InputError);  // outside
  pl.set_goals({xy(2, 2)});
  pl.compute_field();
  EXPECT_FALSE(pl.plan(xy(20, 3)).reachable);
  EXPECT_THROW(pl.plan(xy(15, 3)), InputError);  // start in an obstacle
  EXPECT_THROW(pl.plan(xy(-1, 3)), InputError);  // outside the grid
  EXPECT_THROW(pl.plan({1, 2, 3}), InputError);  // wrong dimension
}

TEST(Planner, PeriodicAxisWraps) {
  // A wall at x = 10 splits the strip; only the wrap of axis 0 connects x = 5 to x = 15.
  Grid g{GridShape({20, 9}, {true, false})};
  for (Index y = 0; y < 9; ++y) g.set(xy(10, y), CellKind::DirichletObstacle);
  Planner pl;
  pl.set_grid(g);
  pl.set_goals({xy(5, 4)});
  pl.compute_field();
  const PlanResult r = pl.plan(xy(15, 4));
  expect_good_path(pl.grid(), r, "wrap");
  // the way round through the wrap is 10 cells; the path must not be much longer
  EXPECT_LT(r.path.length_cells, 11.0);
  bool crossed = false;
  for (Index i = 0; i + 1 < r.path.size(); ++i)
    crossed |= std::abs(r.path.point(i + 1)[0] - r.path.point(i)[0]) > 5.0;
  EXPECT_TRUE(crossed);
}

TEST(Planner, NeumannDeadEndIsEscapedAndMixedNeedsNoEscape) {
  Grid g{GridShape({40, 12})};
  for (auto& c : g.cells()) c = CellKind::DirichletObstacle;
  for (Index x = 0; x < 40; ++x) g.set(xy(x, 1), CellKind::Free);
  for (Index y = 2; y < 11; ++y) g.set(xy(20, y), CellKind::Free);
  Planner pl;
  pl.set_grid(g);
  pl.set_goals({xy(0, 1)});
  pl.set_boundary(BoundaryMix::Neumann, 0.0);
  pl.compute_field();
  const PlanResult rn = pl.plan(xy(20, 10));
  expect_good_path(pl.grid(), rn, "neumann");
  EXPECT_GE(rn.escapes, 1);
  pl.set_boundary(BoundaryMix::Mixed, 0.5);
  pl.compute_field();
  const PlanResult rm = pl.plan(xy(20, 10));
  expect_good_path(pl.grid(), rm, "mixed");
  EXPECT_EQ(rm.escapes, 0);
}

TEST(Planner, FieldFilesInPhiAndLogForm) {
  Grid g = generate_maze({63, 63}, 2);
  Planner pl;
  pl.set_grid(g);
  pl.set_goals({xy(0, 0)});
  pl.compute_field();
  const Coord far = xy(60, 60);
  ASSERT_EQ(pl.grid().at(far), CellKind::Free);
  const PlanResult direct = pl.plan(far);
  expect_good_path(pl.grid(), direct, "direct");
  // log form keeps the whole range: the same path without escapes
  const std::string log_file = tmp_path("log.npy"), phi_file = tmp_path("phi.npy");
  write_npy_field(log_file, g.shape(), pl.field().log_values());
  Planner from_log;
  from_log.set_grid(g);
  from_log.set_goals({xy(0, 0)});
  from_log.load_field(log_file);
  const PlanResult rl = from_log.plan(far);
  expect_good_path(from_log.grid(), rl, "log file");
  EXPECT_EQ(rl.escapes, 0);
  EXPECT_NEAR(rl.path.length_cells, direct.path.length_cells, 1e-3 * direct.path.length_cells);
  // phi form: double has lost the far part (phi == 1); the planner still arrives, by escapes
  std::vector<double> phi = pl.field().log_values();
  for (double& v : phi) v = 1.0 - std::exp(v);
  write_npy_field(phi_file, g.shape(), phi);
  Planner from_phi;
  from_phi.set_grid(g);
  from_phi.set_goals({xy(0, 0)});
  from_phi.load_field(phi_file);
  const PlanResult rp = from_phi.plan(far);
  expect_good_path(from_phi.grid(), rp, "phi file");
  // bad files: another shape, values that are no potential
  write_npy_field(phi_file, GridShape({10, 10}), std::vector<double>(100, 0.5));
  EXPECT_THROW(from_phi.load_field(phi_file), InputError);
  std::vector<double> bad(static_cast<std::size_t>(g.size()), -1.0);
  bad[7] = 0.5;
  write_npy_field(phi_file, g.shape(), bad);
  test::expect_input_error([&] { from_phi.load_field(phi_file); }, {phi_file, "7,0"});
  std::filesystem::remove(log_file);
  std::filesystem::remove(phi_file);
}

TEST(Planner, MemoisedValidityAgreesWithTracingEveryCell) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    Grid g = generate_random({40, 40}, 0.3, seed);
    Planner pl;
    pl.set_grid(g);
    for (Index c = 0;; ++c)
      if (g[c] == CellKind::Free) {
        pl.set_goals({g.shape().coord(c)});
        break;
      }
    pl.compute_field();
    const ValidityReport exact = pl.validity(false), memo = pl.validity(true);
    EXPECT_EQ(exact.reachable_cells, memo.reachable_cells);
    EXPECT_EQ(exact.reached_cells, memo.reached_cells);
    EXPECT_EQ(exact.percent, 100.0);
  }
}

TEST(Streamline, SegmentCheckAgreesWithSeparatingAxes) {
  Grid g = generate_random({12, 12}, 0.4, 5);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 12.0), step(-1.5, 1.5);
  int blocked = 0;
  for (int i = 0; i < 20000; ++i) {
    const double a[2] = {u(rng), u(rng)};
    const double b[2] = {a[0] + step(rng), a[1] + step(rng)};
    const SegmentCheck sc = check_segment(g, a, b);
    bool ref = false;
    for (Index y = -2; y <= 13; ++y)
      for (Index x = -2; x <= 13; ++x) {
        const bool out = x < 0 || y < 0 || x >= 12 || y >= 12;
        if ((out || is_blocked(g.at(xy(x, y)))) &&
            test::segment_meets_open_square({a[0], a[1]}, {b[0], b[1]}, static_cast<double>(x),
                                            static_cast<double>(y)))
          ref = true;
      }
    EXPECT_EQ(sc.blocked, ref) << a[0] << "," << a[1] << " -> " << b[0] << "," << b[1];
    blocked += ref;
  }
  EXPECT_GT(blocked, 5000);
}

}  // namespace
}  // namespace hfgrid
