// Reactive planning (§4 of the paper, docs/reactive.md): the admittance term, contact, field updates, the
// paper's Fig. 7 and Fig. 8 scenarios, a seeded random family checked against BFS, and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include "hfgrid/core/error.h"
#include "hfgrid/core/map_io.h"
#include "hfgrid/react/admittance.h"
#include "hfgrid/react/render.h"
#include "hfgrid/react/scenarios.h"
#include "hfgrid/react/simulation.h"
#include "private_temp.h"

namespace hfgrid {
namespace {

// Every point of a path is free in the true world, and consecutive points differ along one axis
// by at most half a cell (so no segment cuts a blocked cell's corner). Independent of the simulator.
void expect_path_free(const Grid& truth, const std::vector<std::vector<double>>& path) {
  for (std::size_t i = 0; i < path.size(); ++i) {
    Coord c;
    for (double x : path[i]) c.push_back(static_cast<Index>(std::llround(x)));
    ASSERT_TRUE(truth.shape().contains(c)) << "point " << i;
    ASSERT_FALSE(is_blocked(truth.at(c))) << "point " << i << " at " << format_coord(c);
    if (i == 0) continue;
    int moved = 0;
    for (std::size_t a = 0; a < path[i].size(); ++a) moved += path[i][a] != path[i - 1][a];
    ASSERT_LE(moved, 1) << "segment " << i << " moves along more than one axis";
  }
}

TEST(ReactAdmittance, NdFormEqualsCrossProductFormIn3d) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> nd;
  for (int t = 0; t < 1000; ++t) {
    const std::array<double, 3> a{nd(rng), nd(rng), nd(rng)}, w{nd(rng), nd(rng), nd(rng)};
    const auto ref = admittance_cross3(a, w);  // eq. (15) as printed: -(a x (a x w))
    std::array<double, 3> nd_out{};
    admittance_nd(a, w, nd_out);
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(nd_out[static_cast<std::size_t>(i)], ref[static_cast<std::size_t>(i)],
                  1e-12 * (1 + std::abs(ref[static_cast<std::size_t>(i)])));
  }
  // A hand-computed case: a = e_z, w = e_x + e_z: -(e_z x (e_z x w)) = -(e_z x e_y) = e_x.
  const auto h = admittance_cross3({0, 0, 1}, {1, 0, 1});
  EXPECT_DOUBLE_EQ(h[0], 1.0);
  EXPECT_DOUBLE_EQ(h[1], 0.0);
  EXPECT_DOUBLE_EQ(h[2], 0.0);
}

TEST(ReactAdmittance, TermIsOrthogonalToTheGradientInAnyDimension) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> nd;
  for (int n = 2; n <= 8; ++n)
    for (int t = 0; t < 500; ++t) {
      std::vector<double> a(static_cast<std::size_t>(n)), w(a.size()), out(a.size());
      for (auto& x : a) x = nd(rng);
      for (auto& x : w) x = nd(rng);
      admittance_nd(a, w, out);
      double dot = 0.0, scale = 0.0;
      for (std::size_t i = 0; i < a.size(); ++i) {
        dot += a[i] * out[i];
        scale += std::abs(a[i] * out[i]);
      }
      EXPECT_LE(std::abs(dot), 1e-12 * (1.0 + scale)) << "n = " << n;
      // The velocity's admittance part is orthogonal to a unit g, too.
      double gn = 0.0;
      for (double x : a) gn += x * x;
      for (auto& x : a) x /= std::sqrt(gn);
      const auto v = admittance_velocity(a, w, 1e-3);
      double along = 0.0;
      for (std::size_t i = 0; i < a.size(); ++i) along += (v[i] - a[i]) * a[i];
      EXPECT_NEAR(along, 0.0, 1e-9) << "n = " << n;
    }
}

TEST(ReactAdmittance, HeadOnContactSlidesAlongTheWall) {
  // g into a wall whose normal is -e_x, at 30 degrees: the admittance velocity's tangential part
  // points the way g's tangential part does, and it leaves the wall (q_dot_x < g_x).
  const std::vector<double> g{std::cos(0.5236), std::sin(0.5236)}, w{-1.0, 0.0};
  const auto v = admittance_velocity(g, w, 1e-3);
  EXPECT_GT(v[1], 0.0);
  EXPECT_LT(v[0], g[0]);
}

TEST(ReactScenarios, Fig7AdmittanceAloneReachesTheGoal) {
  const ReactScenario s = react_fig7_scenario();
  ReactParams p;
  p.update = ReactUpdate::None;
  p.max_steps = 4000;
  const ReactResult r = simulate_react(s.truth, s.known, s.start, s.goal, p);
  EXPECT_TRUE(r.reached) << r.reason;
  EXPECT_FALSE(r.entered_obstacle);
  EXPECT_GT(r.contacts, 0);  // it did have to feel its way around
  expect_path_free(s.truth, r.path);
  // Plain gradient descent meets the wall head-on and stalls there.
  p.controller = ReactController::GradientDescent;
  const ReactResult gd = simulate_react(s.truth, s.known, s.start, s.goal, p);
  EXPECT_FALSE(gd.reached);
}

TEST(ReactScenarios, Fig8FieldUpdatesEscapeOverTheTop) {
  const ReactScenario s = react_fig8_scenario();
  ReactParams p;
  p.update = ReactUpdate::Jacobi;
  p.iters_per_step = 20;
  p.max_steps = 6000;
  const ReactResult r = simulate_react(s.truth, s.known, s.start, s.goal, p);
  EXPECT_TRUE(r.reached) << r.reason;
  EXPECT_FALSE(r.entered_obstacle);
  expect_path_free(s.truth, r.path);
  double min_y = 1e9;
  for (const auto& q : r.path) min_y = std::min(min_y, q[1]);
  EXPECT_LT(min_y, 12.0) << "the path should go through the upper channel";
  // Without updates, the field keeps pointing into the blocked channel.
  p.update = ReactUpdate::None;
  EXPECT_FALSE(simulate_react(s.truth, s.known, s.start, s.goal, p).reached);
}

TEST(ReactScenarios, Fig8WithWarmStartedMultigrid) {
  const ReactScenario s = react_fig8_scenario();
  ReactParams p;
  p.update = ReactUpdate::Solver;
  p.iters_per_step = 1;
  p.max_steps = 6000;
  const ReactResult r = simulate_react(s.truth, s.known, s.start, s.goal, p);
  EXPECT_TRUE(r.reached) << r.reason;
  expect_path_free(s.truth, r.path);
}

struct Rates {
  int reached = 0, entered = 0;
  long worst_stall = 0, worst_contact_run = 0;
};

Rates run_family(ReactUpdate update, ReactController controller, int count, long max_steps) {
  Rates rates;
  for (int seed = 0; seed < count; ++seed) {
    const ReactScenario s = react_random_scenario(static_cast<std::uint64_t>(seed), 32);
    // The scenario's own claim is checked here by an independent BFS.
    EXPECT_TRUE(grid_connected(s.truth, s.truth.shape().index(s.start), s.truth.shape().index(s.goal)));
    ReactParams p;
    p.update = update;
    p.controller = controller;
    p.max_steps = max_steps;
    const ReactResult r = simulate_react(s.truth, s.known, s.start, s.goal, p);
    rates.reached += r.reached;
    rates.entered += r.entered_obstacle;
    rates.worst_stall = std::max(rates.worst_stall, r.worst_stall_steps);
    rates.worst_contact_run = std::max(rates.worst_contact_run, r.worst_contact_run);
    if (update != ReactUpdate::None && controller == ReactController::Admittance) {
      EXPECT_TRUE(r.reached) << "seed " << seed << ": " << r.reason;
      expect_path_free(s.truth, r.path);
    }
  }
  return rates;
}

TEST(ReactRandom, HundredScenariosWithFieldUpdates) {
  const Rates r = run_family(ReactUpdate::Jacobi, ReactController::Admittance, 100, 4000);
  std::printf(
      "[react] jacobi + admittance: %d/100 reached, worst stall %ld steps, longest contact run %ld steps\n",
      r.reached, r.worst_stall, r.worst_contact_run);
  EXPECT_GE(r.reached, 99);
  EXPECT_EQ(r.entered, 0);
  EXPECT_LE(r.worst_stall, 2) << "the controller stalled at a contact";
  EXPECT_LE(r.worst_contact_run, 200) << "the controller chattered at a contact";
  const Rates mg = run_family(ReactUpdate::Solver, ReactController::Admittance, 100, 4000);
  std::printf("[react] multigrid + admittance: %d/100 reached, worst stall %ld steps\n", mg.reached,
              mg.worst_stall);
  EXPECT_GE(mg.reached, 99);
  EXPECT_EQ(mg.entered, 0);
}

TEST(ReactRandom, ComparisonRatesWithoutUpdatesAndWithoutAdmittance) {
  const Rates none = run_family(ReactUpdate::None, ReactController::Admittance, 100, 4000);
  const Rates gd = run_family(ReactUpdate::Jacobi, ReactController::GradientDescent, 100, 4000);
  const Rates gd_none = run_family(ReactUpdate::None, ReactController::GradientDescent, 100, 4000);
  std::printf(
      "[react] admittance only (no updates): %d/100; gradient descent + jacobi: %d/100; gradient descent, "
      "no updates: %d/100 (worst stall %ld steps)\n",
      none.reached, gd.reached, gd_none.reached, gd_none.worst_stall);
  EXPECT_EQ(none.entered + gd.entered + gd_none.entered, 0);
  EXPECT_LE(gd_none.reached, none.reached);  // admittance does help when the field is never updated
  EXPECT_LT(none.reached, 100);  // hidden obstacles do trap the admittance-only controller sometimes
}

TEST(ReactBadInput, MapsOfDifferentSizes) {
  const Grid a(GridShape({16, 16})), b(GridShape({16, 17}));
  EXPECT_THROW(simulate_react(a, b, {1, 1}, {10, 10}, {}), InputError);
  Grid p(GridShape({16, 16}));
  p.shape().set_periodic(0, true);
  EXPECT_THROW(simulate_react(a, p, {1, 1}, {10, 10}, {}), InputError);
}

TEST(ReactBadInput, StartOrGoalInATrueObstacle) {
  Grid truth(GridShape({16, 16}));
  const Grid known = truth;
  truth.set(Coord{2, 2}, CellKind::DirichletObstacle);
  EXPECT_THROW(simulate_react(truth, known, {2, 2}, {10, 10}, {}), InputError);
  EXPECT_THROW(simulate_react(truth, known, {10, 10}, {2, 2}, {}), InputError);
  EXPECT_THROW(simulate_react(truth, known, {20, 2}, {10, 10}, {}), InputError);
  EXPECT_THROW(simulate_react(truth, known, {1, 2, 3}, {10, 10}, {}), InputError);
  // The model may lack obstacles, not invent them.
  EXPECT_THROW(simulate_react(known, truth, {5, 5}, {10, 10}, {}), InputError);
}

TEST(ReactBadInput, UnreachableGoalEndsWithinTheBudget) {
  Grid truth(GridShape({24, 24}));
  const Grid known = truth;
  for (Index y = 0; y < 24; ++y) truth.set(Coord{12, y}, CellKind::DirichletObstacle);  // an unknown wall
  for (auto update : {ReactUpdate::None, ReactUpdate::Jacobi}) {
    ReactParams p;
    p.update = update;
    p.max_steps = 3000;
    const ReactResult r = simulate_react(truth, known, {3, 12}, {20, 12}, p);
    EXPECT_FALSE(r.reached);
    EXPECT_LE(r.steps, p.max_steps);
    EXPECT_FALSE(r.reason.empty());
    EXPECT_FALSE(r.entered_obstacle);
  }
}

TEST(ReactArm, PeriodicCspaceWraps) {
  // A 3-D C-space-like grid, periodic along axis 0, with a hidden slab: the effector reaches a
  // goal that is shorter across the wrap-around.
  GridShape shape({24, 12, 6}, {true, false, false});
  Grid known(shape);
  Grid truth = known;
  for (Index y = 3; y < 10; ++y)
    for (Index z = 0; z < 6; ++z) truth.set(Coord{1, y, z}, CellKind::DirichletObstacle);
  ReactParams p;
  p.max_steps = 4000;
  const ReactResult r = simulate_react(truth, known, {4, 6, 2}, {20, 6, 3}, p);
  EXPECT_TRUE(r.reached) << r.reason;
  EXPECT_FALSE(r.entered_obstacle);
  double lo = 1e9;
  for (const auto& q : r.path) lo = std::min(lo, q[0]);
  EXPECT_LT(lo, 0.5) << "expected the wrap-around route through x = 0";
}

TEST(ReactScenarios, MapFilesInDocsAreTheBuiltScenarios) {
  // docs/reactive.md runs the CLI on these files; they must stay the scenarios tested here.
  const std::string dir = HFGRID_DOCS_DATA_DIR;
  const ReactScenario f7 = react_fig7_scenario(), f8 = react_fig8_scenario(),
                      r3 = react_random_scenario(3, 32);
  EXPECT_EQ(load_map(dir + "/react_fig7_true.map"), f7.truth);
  EXPECT_EQ(load_map(dir + "/react_fig7_known.map"), f7.known);
  EXPECT_EQ(load_map(dir + "/react_fig8_true.map"), f8.truth);
  EXPECT_EQ(load_map(dir + "/react_fig8_known.map"), f8.known);
  EXPECT_EQ(load_map(dir + "/react_random3_true.map"), r3.truth);
  EXPECT_EQ(load_map(dir + "/react_random3_known.map"), r3.known);
}

TEST(ReactFrames, StripIsWrittenWithOneTilePerFrame) {
  const ReactScenario s = react_fig7_scenario();
  ReactParams p;
  p.update = ReactUpdate::None;
  p.frame_every = 20;
  p.max_steps = 4000;
  const ReactResult r = simulate_react(s.truth, s.known, s.start, s.goal, p);
  ASSERT_GE(r.frames.size(), 2u);
  const test::PrivateTempDir tmp("hfgrid_react_frames");
  const auto dir = tmp.path();
  const std::string strip = write_react_frames(dir.string(), s.truth, s.known, r.frames, 2, 4);
  const Image im = read_png(strip);
  EXPECT_EQ(im.height, 96);
  EXPECT_EQ(im.width, 4 * 96 + 3 * 6);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace hfgrid
