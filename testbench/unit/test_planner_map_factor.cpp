// One factorisation of a map for the fields of all its goals (map_factor.h): each goal's field
// against the per-goal wide Cholesky of that goal (its own ordering, in bands of that goal's
// distance), the analytic corridor decay, the underflow check on a map whose goal-independent
// factor does lose its far field, and the scenario runner's use of it.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <numbers>
#include <random>

#include "hfgrid/core/error.h"
#include "hfgrid/core/laplace_system.h"
#include "hfgrid/core/map_generator.h"
#include "hfgrid/core/map_io.h"
#include "hfgrid/planner/map_factor.h"
#include "hfgrid/planner/planner.h"
#include "hfgrid/planner/scenario_runner.h"
#include "hfgrid/planner/wide_field.h"
#include "test_planner_helpers.h"

namespace hfgrid {
namespace {

/// The largest relative difference |u - u_ref| / u_ref over the cells where u_ref > 0, and
/// whether both fields vanish at the same cells.
struct Agreement {
  double worst = 0.0;
  Index zero_mismatches = 0;
};
Agreement compare(const WideField& got, const WideField& ref) {
  Agreement a;
  for (std::size_t c = 0; c < ref.u.size(); ++c) {
    const Wide& r = ref.u[c];
    const Wide& x = got.u[c];
    if (r.is_zero() != x.is_zero()) {
      ++a.zero_mismatches;
      continue;
    }
    if (r.is_zero()) continue;
    a.worst = std::max(a.worst, std::abs(std::expm1(x.log() - r.log())));
  }
  return a;
}

Grid with_goal(const Grid& map, const Coord& goal, CellKind obstacle) {
  Grid g = map;
  g.set(goal, CellKind::Goal);
  g.set_obstacle_kind(obstacle);
  return g;
}

TEST(MapFactor, EachGoalsFieldMatchesTheWideCholeskyOfThatGoalOnStreetMaps) {
  for (const char* name : {"Berlin_1_256", "Milan_2_256"}) {
    const std::string path = std::string(HFGRID_MOVINGAI_DIR) + "/" + name + ".map";
    const Grid map = read_movingai_map(path);
    const auto scen = read_scenarios(path + ".scen");
    for (CellKind kind : {CellKind::DirichletObstacle, CellKind::NeumannObstacle}) {
      std::string why;
      const auto mf = MapFactor::make(map, kind, &why);
      ASSERT_TRUE(mf.has_value()) << name << ": " << why;
      EXPECT_GE(mf->stats().smallest_entry, MapFactor::kSmallestEntry);
      EXPECT_GT(mf->stats().nnz_l, static_cast<double>(mf->stats().unknowns));
      double lowest = 0.0;
      for (std::size_t s = 0; s < scen.size(); s += scen.size() / 5) {
        const Coord& goal = scen[s].goal;
        const Index cell = map.shape().index(goal);
        ASSERT_TRUE(mf->covers(cell));
        const WideField got = mf->field(cell);
        const WideField ref = solve_wide(with_goal(map, goal, kind));
        const Agreement a = compare(got, ref);
        EXPECT_EQ(a.zero_mismatches, 0) << name << " line " << scen[s].line;
        EXPECT_LT(a.worst, 1e-10) << name << " kind " << to_string(kind) << " line " << scen[s].line;
        EXPECT_EQ(got.u[static_cast<std::size_t>(cell)], (Wide{1.0, 0}));
        for (const Wide& w : got.u)
          if (!w.is_zero()) lowest = std::min(lowest, w.log());
      }
      // the Dirichlet fields reach far below where a plain double solve keeps relative digits
      if (kind == CellKind::DirichletObstacle) {
        EXPECT_LT(lowest, std::log(1e-30)) << name;
      }
    }
  }
}

TEST(MapFactor, MatchesTheWideCholeskyIn3DWithAPeriodicAxis) {
  // the factor is n-dimensional (only run_scenarios keeps to 2-D maps): a 14 x 11 x 9 grid with a
  // periodic first axis, 25 % obstacles, against the banded wide Cholesky of each goal
  Grid map = generate_random({14, 11, 9}, 0.25, 4);
  map.shape().set_periodic(0, true);
  for (CellKind kind : {CellKind::DirichletObstacle, CellKind::NeumannObstacle}) {
    const auto mf = MapFactor::make(map, kind);
    ASSERT_TRUE(mf.has_value());
    int goals = 0;
    for (Index cell = 7; cell < map.size() && goals < 6; cell += 97) {
      if (map[cell] != CellKind::Free || !mf->covers(cell)) continue;
      ++goals;
      const Agreement a = compare(mf->field(cell), solve_wide(with_goal(map, map.shape().coord(cell), kind)));
      EXPECT_EQ(a.zero_mismatches, 0) << to_string(kind) << " cell " << cell;
      EXPECT_LT(a.worst, 1e-10) << to_string(kind) << " cell " << cell;
    }
    EXPECT_EQ(goals, 6);
  }
}

TEST(MapFactor, OneWideCorridorFollowsTheAnalyticDecayWhereDoubleUnderflows) {
  // u = sinh(a (len - x)) / sinh(a len), cosh a = 2: the 1-wide case of the corridor solution
  // of test_planner_field.cpp (the ring lies above, below and beyond x = len - 1; the goal at x = 0).
  const Index len = 3000;
  const Grid map{GridShape({len, 1})};
  const auto mf = MapFactor::make(map, CellKind::DirichletObstacle);
  ASSERT_TRUE(mf.has_value());
  const WideField f = mf->field(0);
  const double a = std::acosh(2.0);
  double worst = 0.0;
  for (Index x = 1; x < len; ++x) {
    const double ref =
        -a * static_cast<double>(x) + std::log(-std::expm1(-2.0 * a * static_cast<double>(len - x)) /
                                               -std::expm1(-2.0 * a * static_cast<double>(len)));
    const double got = f.u[static_cast<std::size_t>(x)].log();
    worst = std::max(worst, std::abs(got - ref) / std::abs(ref));
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(-a * static_cast<double>(len - 1), std::log(4.9e-324));  // past the double range
}

/// A 64 x 64 map whose free cells form one 1-wide cycle of about 1 900 cells: a serpentine over
/// the even rows 2..60 (joined at alternate ends), closed by a return corridor along column 0.
Grid serpentine_cycle() {
  const Index n = 64;
  Grid g{GridShape({n, n})};
  for (auto& c : g.cells()) c = CellKind::DirichletObstacle;
  auto open = [&](Index x, Index y) { g.set(Coord{x, y}, CellKind::Free); };
  const Index first = 2, last = 60;
  for (Index y = first; y <= last; y += 2) {
    for (Index x = 2; x <= n - 3; ++x) open(x, y);
    if (y < last) open(((y - first) / 2) % 2 == 0 ? n - 3 : 2, y + 1);  // the turn to the next row
  }
  for (Index y = first; y <= last; ++y) open(0, y);  // the return corridor
  open(1, first);
  open(1, last);
  return g;
}

TEST(MapFactor, DeclinesAFactorWhoseFarLinksUnderflowAndSuchAFactorWouldBeWrong) {
  const Grid map = serpentine_cycle();
  std::string why;
  EXPECT_FALSE(MapFactor::make(map, CellKind::DirichletObstacle, &why).has_value());
  EXPECT_NE(why.find("below 2^-960"), std::string::npos) << why;

  // The premise: the same goal-independent factor, used anyway, cuts the far field off. Its
  // column of a goal against the per-goal wide Cholesky of that goal (banded, which keeps it).
  const LaplaceSystem sys = assemble_laplace(map);
  WideCholesky chol;
  chol.analyze(sys.a, std::vector<int>(static_cast<std::size_t>(sys.unknowns()), 0), true);
  chol.factorize(sys.a);
  EXPECT_LT(chol.smallest_offdiagonal(), MapFactor::kSmallestEntry);
  const Coord goal{2, 2};
  const Index g = sys.unknown_of_cell[static_cast<std::size_t>(map.shape().index(goal))];
  std::vector<Wide> v;
  chol.solve_unit(g, v);
  const auto perm = chol.permutation();
  const WideField ref = solve_wide(with_goal(map, goal, CellKind::DirichletObstacle));
  const Wide vg = v[static_cast<std::size_t>(std::find(perm.begin(), perm.end(), g) - perm.begin())];
  double worst = 0.0;
  for (std::size_t k = 0; k < v.size(); ++k) {
    const Index cell = sys.cell_of_unknown[static_cast<std::size_t>(perm[k])];
    if (cell == map.shape().index(goal)) continue;
    const Wide& r = ref.u[static_cast<std::size_t>(cell)];
    ASSERT_FALSE(r.is_zero());  // the whole cycle is reachable
    const double lu = v[k].is_zero() ? -std::numeric_limits<double>::infinity() : v[k].log() - vg.log();
    worst = std::max(worst, std::abs(std::expm1(std::min(lu - r.log(), 700.0))));
  }
  EXPECT_GT(worst, 1e-3) << "the unchecked factor should lose part of the far field";

  // The scenario runner falls back to per-scenario fields and says why.
  std::vector<Scenario> scen;
  for (Index x : {5, 30, 58}) {
    Scenario s;
    s.width = s.height = 64;
    s.line = static_cast<long>(scen.size()) + 2;
    s.goal = {x, 2};
    s.start = {x, 60};
    scen.push_back(s);
  }
  const auto runs = run_scenarios(map, scen, "cycle.scen", BoundaryMix::Dirichlet, {}, {}, true, {}, 1,
                                  ScenarioFields::MapFactor);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].factor_fields, 0);
  EXPECT_NE(runs[0].factor_note.find("dirichlet component not factored"), std::string::npos)
      << runs[0].factor_note;
  EXPECT_EQ(runs[0].reached, 3);
  EXPECT_EQ(runs[0].failures, 0);
}

TEST(MapFactor, AGoalInAFloatingNeumannPocketGetsItsOwnField) {
  // 40 x 40 free, a walled pocket (inside 20..24 x 20..24) that touches no ring: with Neumann
  // walls it floats (not an unknown of the goal-less map), with Dirichlet walls it does not.
  Grid map{GridShape({40, 40})};
  for (Index y = 19; y <= 25; ++y)
    for (Index x = 19; x <= 25; ++x)
      if (x == 19 || x == 25 || y == 19 || y == 25) map.set(Coord{x, y}, CellKind::DirichletObstacle);
  const Index pocket = map.shape().index(Coord{22, 22}), outside = map.shape().index(Coord{5, 5});
  const auto mn = MapFactor::make(map, CellKind::NeumannObstacle);
  const auto md = MapFactor::make(map, CellKind::DirichletObstacle);
  ASSERT_TRUE(mn && md);
  EXPECT_FALSE(mn->covers(pocket));
  EXPECT_TRUE(mn->covers(outside));
  EXPECT_TRUE(md->covers(pocket));
  EXPECT_THROW((void)mn->field(pocket), InputError);
  EXPECT_THROW((void)mn->field(-1), InputError);
  EXPECT_THROW((void)MapFactor::make(map, CellKind::Free), InputError);

  // the runner solves the uncovered component on its own: every query arrives
  std::vector<Scenario> scen;
  for (const auto& [start, goal] :
       std::vector<std::pair<Coord, Coord>>{{{21, 21}, {22, 23}}, {{2, 30}, {5, 5}}, {{35, 3}, {30, 36}}}) {
    Scenario s;
    s.width = s.height = 40;
    s.line = static_cast<long>(scen.size()) + 2;
    s.start = start;
    s.goal = goal;
    scen.push_back(s);
  }
  const auto runs = run_scenarios(map, scen, "pocket.scen", BoundaryMix::Mixed, {0.0, 0.5, 1.0}, {}, true, {},
                                  2, ScenarioFields::MapFactor);
  ASSERT_EQ(runs.size(), 3u);
  for (const auto& run : runs) {
    EXPECT_EQ(run.factor_fields, 5);  // all but the pocket goal's Neumann component
    EXPECT_TRUE(run.factor_note.empty()) << run.factor_note;
    EXPECT_GT(run.factor_s, 0.0);
    EXPECT_EQ(run.reached, 3) << "k = " << run.k;
  }
}

// Scenario sets through the map's factor against the same sets solved per scenario: the same
// reachability (and BFS's), every reachable query arrives without crossing a blocked cell, and
// the paths agree closely (the fields agree to about 1e-7, the layered multigrid's accuracy);
// with one worker or two, the factor's results are the same to the bit.
TEST(RunScenarios, TheMapsFactorGivesThePerScenarioResults) {
  Grid map = generate_random({160, 160}, 0.25, 7);
  std::vector<Scenario> scen = test::random_scenarios(map, 12, 5);
  const std::vector<double> ks{0.0, 0.5, 1.0};
  const auto per = run_scenarios(map, scen, "r.scen", BoundaryMix::Mixed, ks, {}, true, {}, 2,
                                 ScenarioFields::PerScenario);
  const auto fac1 =
      run_scenarios(map, scen, "r.scen", BoundaryMix::Mixed, ks, {}, true, {}, 1, ScenarioFields::MapFactor);
  const auto fac2 = run_scenarios(map, scen, "r.scen", BoundaryMix::Mixed, ks, {}, true, {}, 2,
                                  ScenarioFields::Auto);  // 12 scenarios on a 2-D map: factored
  ASSERT_EQ(per.size(), 3u);
  double worst_length = 0.0;
  for (std::size_t w = 0; w < 3; ++w) {
    EXPECT_EQ(per[w].factor_fields, 0);
    EXPECT_EQ(fac1[w].factor_fields, 24);
    EXPECT_EQ(fac2[w].factor_fields, 24);
    for (std::size_t i = 0; i < scen.size(); ++i) {
      const auto& p = per[w].results[i];
      const auto& f = fac1[w].results[i];
      Grid g = map;
      g.set(scen[i].goal, CellKind::Goal);
      const bool bfs =
          test::bfs_reaches_goal(g)[static_cast<std::size_t>(map.shape().index(scen[i].start))] != 0;
      EXPECT_EQ(f.reachable, bfs) << "scenario " << i;
      EXPECT_EQ(p.reachable, bfs) << "scenario " << i;
      EXPECT_EQ(f.reached, f.reachable) << "scenario " << i << " k " << ks[w];
      EXPECT_EQ(p.reached, f.reached) << "scenario " << i << " k " << ks[w];
      if (f.reached) {
        EXPECT_EQ(test::first_blocked_crossing(g, f.path), "") << "scenario " << i;
        worst_length = std::max(worst_length, std::abs(f.length_cells - p.length_cells) / p.length_cells);
      }
      EXPECT_EQ(fac2[w].results[i].path.points, f.path.points) << "scenario " << i << " k " << ks[w];
    }
  }
  EXPECT_LT(worst_length, 0.05);
}

TEST(WideCholesky, SolveUnitIsTheColumnOfTheInverse) {
  Grid map = generate_random({30, 20}, 0.2, 3);
  map.set(Coord{0, 0}, CellKind::Source);
  const LaplaceSystem sys = assemble_laplace(map);
  WideCholesky chol;
  chol.factor(sys.a, std::vector<int>(static_cast<std::size_t>(sys.unknowns()), 0));
  const Eigen::MatrixXd inv = Eigen::MatrixXd(sys.a).inverse();  // dense reference
  const auto perm = chol.permutation();
  ASSERT_EQ(static_cast<Index>(perm.size()), sys.unknowns());
  std::vector<Wide> v;
  for (Index i = 0; i < sys.unknowns(); i += 37) {
    chol.solve_unit(i, v);
    for (std::size_t k = 0; k < v.size(); ++k) {
      const double ref = inv(perm[k], i);
      EXPECT_NEAR(v[k].to_double(), ref, 1e-12 * std::abs(ref) + 1e-300) << i << " " << perm[k];
    }
  }
  EXPECT_THROW(chol.solve_unit(sys.unknowns(), v), Error);
  WideCholesky empty;
  EXPECT_THROW(empty.solve_unit(0, v), Error);
}

}  // namespace
}  // namespace hfgrid
