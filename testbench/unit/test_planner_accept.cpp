// The planner's acceptance (docs/planner.md) in the suite: a seeded sample of the MovingAI street-map
// scenarios for k = 0, 0.5 and 1 (the full sets run as `make accept`), and serpentine mazes at 100% validity
// for pure Dirichlet fields.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

#include "hfgrid/core/error.h"
#include "hfgrid/core/map_generator.h"
#include "hfgrid/core/map_io.h"
#include "hfgrid/planner/planner.h"
#include "hfgrid/planner/scenario_runner.h"
#include "test_planner_helpers.h"

namespace hfgrid {
namespace {

const char* const kStreetMaps[] = {"Berlin_1_256", "Boston_2_256", "Denver_2_256", "Milan_2_256"};

class StreetMapSample : public ::testing::TestWithParam<const char*> {};

TEST_P(StreetMapSample, EveryQueryReachesItsGoalWithoutCrossingABlockedCell) {
  const std::string dir = HFGRID_MOVINGAI_DIR;
  const std::string map_path = dir + "/" + GetParam() + ".map", scen_path = map_path + ".scen";
  ASSERT_TRUE(std::filesystem::exists(map_path)) << map_path;
  const Grid map = read_movingai_map(map_path);
  const auto all = read_scenarios(scen_path);
  std::vector<Scenario> sample;
  for (std::size_t i : sample_scenarios(all.size(), 30, 2026)) sample.push_back(all[i]);
  const auto runs = run_scenarios(map, sample, scen_path, BoundaryMix::Mixed, {0.0, 0.5, 1.0}, {}, true);
  ASSERT_EQ(runs.size(), 3u);
  for (const auto& run : runs) {
    EXPECT_EQ(run.failures, 0) << GetParam() << " k = " << run.k;
    EXPECT_EQ(run.reached, 30) << GetParam() << " k = " << run.k;
    for (const auto& r : run.results) {
      Grid g = map;
      g.set(r.scenario.goal, CellKind::Goal);
      EXPECT_TRUE(r.reachable);
      EXPECT_TRUE(test::ends_in_goal(g, r.path)) << "line " << r.scenario.line << " k = " << run.k;
      EXPECT_EQ(test::first_blocked_crossing(g, r.path), "")
          << "line " << r.scenario.line << " k = " << run.k;
      // a path can be no shorter than the straight line
      const double dx = static_cast<double>(r.scenario.goal[0] - r.scenario.start[0]);
      const double dy = static_cast<double>(r.scenario.goal[1] - r.scenario.start[1]);
      EXPECT_GE(r.length_cells, std::hypot(dx, dy) - 1.0);
    }
    // the harmonic paths are smooth and not much longer than optimal on street maps
    EXPECT_GT(run.mean_length_ratio, 0.9);
    EXPECT_LT(run.mean_length_ratio, 1.6) << GetParam() << " k = " << run.k;
    std::cout << "[ planner  ] " << GetParam() << " k = " << run.k << ": " << run.reached
              << "/30 reached, mean length ratio " << run.mean_length_ratio << ", escapes " << run.escapes
              << ", turning p50/p95/p99/max " << run.turning_p50_rad << "/" << run.turning_p95_rad << "/"
              << run.turning_p99_rad << "/" << run.turning_max_rad << " rad, " << run.turning_per_cell_rad
              << " rad per cell\n";
    // smooth: almost every point turns by a few degrees at most
    EXPECT_LT(run.turning_p95_rad, 0.35) << GetParam() << " k = " << run.k;
  }
}

INSTANTIATE_TEST_SUITE_P(Planner, StreetMapSample, ::testing::ValuesIn(kStreetMaps));

// run_scenarios schedules the scenarios' components on worker threads. Whatever the worker count,
// every query must get what a Planner of its own gives (the field of that scenario's goal, the
// same path), in file order, including unreachable starts. 160^2 takes the layered multigrid, and
// its levels are below the multigrid's parallel threshold, so every solve is one thread's. (The
// fields solved scenario by scenario; the map's factor is test_planner_map_factor.cpp's.)
TEST(RunScenarios, WorkersGiveEachScenarioThePlannersOwnResult) {
  Grid map = generate_random({160, 160}, 0.25, 7);
  // a pocket walled off: the start of the last scenario, which no goal reaches
  for (Index y = 79; y <= 81; ++y)
    for (Index x = 79; x <= 81; ++x)
      map.set(Coord{x, y}, x == 80 && y == 80 ? CellKind::Free : CellKind::DirichletObstacle);
  std::vector<Scenario> scen = test::random_scenarios(map, 8, 11);
  scen.back().start = {80, 80};
  const std::vector<double> ks{0.0, 0.5, 1.0};
  int unreachable = 0;
  for (BoundaryMix mix : {BoundaryMix::Mixed, BoundaryMix::Dirichlet, BoundaryMix::Neumann}) {
    // the reference: one Planner per scenario, its field by PlanningField::compute
    std::vector<std::vector<PlanResult>> ref;
    for (const auto& s : scen) {
      Planner pl;
      pl.set_grid(map);
      pl.set_goals({s.goal});
      pl.set_boundary(mix, 0.0);
      pl.compute_field();
      const PlanningField base = pl.field();
      ref.emplace_back();
      for (double k : mix == BoundaryMix::Mixed ? ks : std::vector<double>{0.0}) {
        if (mix == BoundaryMix::Mixed) pl.set_field(base.with_k(k));
        ref.back().push_back(pl.plan(s.start));
      }
    }
    for (int jobs : {1, 2, 3}) {
      const auto runs = run_scenarios(map, scen, "synthetic.scen", mix, ks, {}, true, {}, jobs,
                                      ScenarioFields::PerScenario);
      ASSERT_EQ(runs.size(), mix == BoundaryMix::Mixed ? 3u : 1u);
      for (std::size_t w = 0; w < runs.size(); ++w) {
        ASSERT_EQ(runs[w].results.size(), scen.size());
        for (std::size_t i = 0; i < scen.size(); ++i) {
          const ScenarioResult& got = runs[w].results[i];
          const PlanResult& want = ref[i][w];
          const std::string at = std::string(to_string(mix)) + " jobs " + std::to_string(jobs) + " weight " +
                                 std::to_string(w) + " scenario " + std::to_string(i);
          EXPECT_EQ(got.scenario.line, scen[i].line) << at;
          EXPECT_EQ(got.reachable, want.reachable) << at;
          EXPECT_EQ(got.reached, want.reached) << at;
          EXPECT_EQ(got.escapes, want.escapes) << at;
          EXPECT_EQ(got.length_cells, want.path.length_cells) << at;
          EXPECT_EQ(got.path.points, want.path.points) << at;
          if (got.reachable) {
            EXPECT_GT(got.field_s, 0.0) << at;
          }
          unreachable += !want.reachable;
        }
      }
    }
  }
  EXPECT_GT(unreachable, 0) << "the sample should hold a start in a region without its goal";
  EXPECT_THROW((void)run_scenarios(map, scen, "synthetic.scen", BoundaryMix::Mixed, ks, {}, false, {}, -1),
               InputError);
}

struct MazeCase {
  Index size, width;
};

std::string maze_name(const ::testing::TestParamInfo<MazeCase>& p) {
  return "size" + std::to_string(p.param.size) + "_width" + std::to_string(p.param.width);
}

class SerpentineMaze : public ::testing::TestWithParam<MazeCase> {};

TEST_P(SerpentineMaze, DirichletValidityIsComplete) {
  const auto [size, width] = GetParam();
  const Grid maze = generate_maze({size, size}, width);
  Planner pl;
  pl.set_grid(maze);
  pl.set_goals({{0, 0}});
  pl.set_boundary(BoundaryMix::Dirichlet, 1.0);
  pl.compute_field();
  const ValidityReport v = pl.validity();
  EXPECT_EQ(v.reachable_cells, maze.count(CellKind::Free) - 1);
  EXPECT_EQ(v.percent, 100.0) << v.failed_cells.size() << " failures";
  EXPECT_EQ(v.cells_with_escapes, 0);
  // the far end (the last cell of the serpentine) by a plain query, checked independently
  Coord far{0, 0};
  const auto dist = goal_distance(pl.grid());
  Index best = 0;
  for (Index c = 0; c < maze.size(); ++c)
    if (dist[static_cast<std::size_t>(c)] > dist[static_cast<std::size_t>(best)]) best = c;
  far = maze.shape().coord(best);
  const PlanResult r = pl.plan(far);
  ASSERT_TRUE(r.reached) << r.reason;
  EXPECT_EQ(r.escapes, 0);
  EXPECT_TRUE(test::ends_in_goal(pl.grid(), r.path));
  EXPECT_EQ(test::first_blocked_crossing(pl.grid(), r.path), "");
  EXPECT_GE(r.path.length_cells, static_cast<double>(dist[static_cast<std::size_t>(best)]) * 0.7);
}

INSTANTIATE_TEST_SUITE_P(Planner, SerpentineMaze,
                         ::testing::Values(MazeCase{128, 1}, MazeCase{128, 2}, MazeCase{128, 4},
                                           MazeCase{512, 1}, MazeCase{512, 2}, MazeCase{512, 4}),
                         maze_name);

}  // namespace
}  // namespace hfgrid
