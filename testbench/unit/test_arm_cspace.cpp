// Conservativeness of the arm C-spaces by brute force (exact geometry at many sub-cell
// configurations), and goal cells of end-effector positions against analytic inverse kinematics.
#include <gtest/gtest.h>

#include <random>

#include "hfgrid/arm/cspace.h"
#include "test_arm_helpers.h"

namespace hfgrid {
namespace {

// Checks `samples` configurations per free cell: the 3^n (or 5^n) lattice over the closed cell
// (corners included) plus random ones. Returns {violations, free cells, occupied cells whose
// sampled configurations were all free}.
template <class Collides>
std::array<Index, 3> brute_force(const ArmCSpace& cs, const Collides& collides, int lattice, int random,
                                 Index stride = 1) {
  const int n = cs.dims();
  const auto d = cs.half_widths_rad();
  std::array<Index, 3> out{0, 0, 0};
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (Index c = 0; c < cs.grid.size(); c += stride) {
    const auto qc = cs.cell_centre(c);
    const bool marked_free = cs.grid[c] == CellKind::Free;
    bool any = false;
    int total = 1;
    for (int i = 0; i < n; ++i) total *= lattice;
    for (int s = 0; s < total + random && !(any && !marked_free); ++s) {
      std::vector<double> q = qc;
      int r = s;
      for (int i = 0; i < n; ++i) {
        const double f = s < total ? -1.0 + 2.0 * (r % lattice) / (lattice - 1) : u(rng);
        r /= lattice;
        q[static_cast<std::size_t>(i)] += f * d[static_cast<std::size_t>(i)];
      }
      any = any || collides(q);
    }
    if (marked_free) {
      ++out[1];
      if (any) ++out[0];
    } else if (!any) {
      ++out[2];
    }
  }
  return out;
}

TEST(ArmCSpace, TwoLinkIsConservative) {
  const auto ws = test::make_workcell(
      50, 50, 0.04, {-1.0, -1.0}, {{0.3, 0.3, 0.6, 0.5}, {-0.7, -0.6, -0.5, 0.2}, {0.1, -0.5, 0.8, -0.35}});
  PlanarArm arm{{0.5, 0.4}, {0.06, 0.04}, {0.0, 0.0}, {JointRange{}, JointRange{}}};
  const auto cs = build_planar_cspace(arm, ws, {64});
  EXPECT_TRUE(cs.grid.shape().periodic(0) && cs.grid.shape().periodic(1));
  const auto r = brute_force(
      cs, [&](const std::vector<double>& q) { return planar_config_collides(arm, ws, q); }, 5, 8);
  EXPECT_EQ(r[0], 0) << "free cells with a colliding configuration";
  const Index occupied = cs.grid.size() - r[1];
  EXPECT_GT(r[1], cs.grid.size() / 4);
  EXPECT_GT(occupied, cs.grid.size() / 10);
  // Not over-conservative: few occupied cells have all sampled configurations free.
  EXPECT_LT(static_cast<double>(r[2]), 0.35 * static_cast<double>(occupied)) << r[2] << " of " << occupied;
  std::cout << "2-link 64^2: " << r[1] << " free, " << occupied << " occupied, " << r[2]
            << " occupied cells without a sampled collision\n";
}

TEST(ArmCSpace, TwoLinkWithLimitsAndOffsetBase) {
  const auto ws = test::make_workcell(60, 40, 0.05, {-0.5, -1.0}, {{1.0, -0.2, 1.3, 0.6}});
  PlanarArm arm{{0.6, 0.5},
                {0.08, 0.05},
                {0.7, -0.1},
                {JointRange::limited(-2.0, 2.5), JointRange::limited(-2.8, 2.8)}};
  const auto cs = build_planar_cspace(arm, ws, {40, 48});
  EXPECT_FALSE(cs.grid.shape().periodic(0));
  EXPECT_EQ(cs.grid.shape().extent(1), 48);
  const auto r = brute_force(
      cs, [&](const std::vector<double>& q) { return planar_config_collides(arm, ws, q); }, 5, 4);
  EXPECT_EQ(r[0], 0);
  EXPECT_GT(r[1], 100);
}

TEST(ArmCSpace, ThreeLinkIsConservative) {
  const auto ws =
      test::make_workcell(50, 50, 0.04, {-1.0, -1.0}, {{0.35, 0.2, 0.6, 0.45}, {-0.6, -0.5, -0.4, 0.0}});
  PlanarArm arm{{0.4, 0.3, 0.2}, {0.05, 0.04, 0.03}, {0.0, 0.0}, {JointRange{}, JointRange{}, JointRange{}}};
  const auto cs = build_planar_cspace(arm, ws, {28});
  const auto r = brute_force(
      cs, [&](const std::vector<double>& q) { return planar_config_collides(arm, ws, q); }, 3, 3);
  EXPECT_EQ(r[0], 0);
  EXPECT_GT(r[1], cs.grid.size() / 5);
  EXPECT_LT(r[1], cs.grid.size());
}

TEST(ArmCSpace, SpatialBoxesIsConservative) {
  auto ws = Workspace3D::from_boxes({{{-2, -2, -0.2}, {2, 2, -0.06}},
                                     {{0.3, -0.2, -0.06}, {0.6, 0.2, 0.5}},
                                     {{-0.5, 0.3, 0.3}, {-0.3, 0.6, 0.9}}});
  SpatialArm arm;
  arm.column_m = 0.4;
  arm.lengths_m = {0.5, 0.4};
  arm.widths_m = {0.1, 0.06, 0.05};
  const auto cs = build_spatial_cspace(arm, ws, {28});
  const auto r = brute_force(
      cs,
      [&](const std::vector<double>& q) {
        return spatial_config_collides(arm, ws, {q[0], q[1], q[2]});
      },
      3, 3);
  EXPECT_EQ(r[0], 0);
  EXPECT_GT(r[1], cs.grid.size() / 5);
  EXPECT_LT(r[1], cs.grid.size());
}

TEST(ArmCSpace, SpatialVoxelsIsConservative) {
  Grid vox(GridShape({36, 36, 24}));
  const double res = 0.04;
  const std::array<double, 3> org{-0.72, -0.72, -0.1};
  for (Index z = 0; z < 24; ++z)
    for (Index y = 0; y < 36; ++y)
      for (Index x = 0; x < 36; ++x) {
        const bool block = x >= 24 && x < 30 && y >= 14 && y < 22 && z < 16;  // x in [0.24, 0.48)
        const bool floor = z < 2;
        if (block || floor) vox.set(Coord{x, y, z}, CellKind::DirichletObstacle);
      }
  const auto ws = Workspace3D::from_voxels(vox, res, org);
  SpatialArm arm;
  arm.column_m = 0.2;
  arm.base_m = {0, 0, 0.1};
  arm.lengths_m = {0.3, 0.25};
  arm.widths_m = {0.04, 0.04, 0.04};
  const auto cs = build_spatial_cspace(arm, ws, {24});
  const auto r = brute_force(
      cs,
      [&](const std::vector<double>& q) {
        return spatial_config_collides(arm, ws, {q[0], q[1], q[2]});
      },
      3, 2);
  EXPECT_EQ(r[0], 0);
  EXPECT_GT(r[1], cs.grid.size() / 10);
}

TEST(ArmGoals, TwoLinkBothElbowSolutions) {
  const auto ws = test::make_workcell(50, 50, 0.04, {-1.0, -1.0}, {});
  PlanarArm arm{{0.5, 0.4}, {0.0, 0.0}, {0.0, 0.0}, {JointRange{}, JointRange{}}};
  const auto cs = build_planar_cspace(arm, ws, {128});
  const std::array<double, 2> goal{0.5, 0.3};
  const auto cells = planar_goal_cells(cs, arm, ws, goal);
  ASSERT_FALSE(cells.empty());
  // Analytic inverse kinematics (Craig §4.6): c2 = (x^2 + y^2 - L1^2 - L2^2) / (2 L1 L2),
  // q2 = +-acos(c2), q1 = atan2(y, x) - atan2(L2 sin q2, L1 + L2 cos q2).
  // The goal is the workspace cell holding (0.5, 0.3); use its centre.
  const auto gc = ws.to_cell(goal[0], goal[1]);
  const auto gw = ws.meta().cell_to_world(std::round(gc[0]), std::round(gc[1]), 50);
  const double x = gw[0], y = gw[1];
  const double c2 = (x * x + y * y - 0.25 - 0.16) / (2 * 0.5 * 0.4);
  for (double sgn : {1.0, -1.0}) {
    const double q2 = sgn * std::acos(c2);
    const double q1 = std::atan2(y, x) - std::atan2(0.4 * std::sin(q2), 0.5 + 0.4 * std::cos(q2));
    double best = 1e9;
    for (const auto& g : cells) {
      const auto q = cs.cell_centre(g.cell);
      best = std::min(best, std::max(test::angle_dist(q[0], q1), test::angle_dist(q[1], q2)));
    }
    // The cell holding the analytic solution, or its neighbour (the solution for the goal cell's
    // centre may sit in a cell whose lattice reached the goal cell from the side).
    EXPECT_LT(best, 1.01 * cs.axes[0].step_rad()) << "elbow " << (sgn > 0 ? "down" : "up") << " missing";
  }
  // Every goal configuration puts the end effector into the goal's workspace cell and lies in its cell.
  const Index goal_cell = ws.cell_at(goal[0], goal[1]);
  for (const auto& g : cells) {
    const auto e = arm.end_effector(g.q_rad);
    EXPECT_EQ(ws.cell_at(e[0], e[1]), goal_cell);
    EXPECT_EQ(cs.cell_of(g.q_rad, "goal"), g.cell);
  }
}

TEST(ArmGoals, ThreeLinkSelfMotionSet) {
  const auto ws = test::make_workcell(50, 50, 0.04, {-1.0, -1.0}, {});
  PlanarArm arm{{0.4, 0.3, 0.2}, {0, 0, 0}, {0.0, 0.0}, {JointRange{}, JointRange{}, JointRange{}}};
  const auto cs = build_planar_cspace(arm, ws, {64});
  const auto cells = planar_goal_cells(cs, arm, ws, {0.45, 0.2});
  // A 1-D self-motion manifold (two of them: elbow up and down) through a 3-D C-space: at least a
  // few cells per joint-1 value over a wide range of joint-1 angles.
  std::vector<char> q1_seen(64, 0);
  for (const auto& g : cells) q1_seen[static_cast<std::size_t>(g.cell % 64)] = 1;
  int seen = 0;
  for (char s : q1_seen) seen += s;
  EXPECT_GT(seen, 16);
  EXPECT_GT(static_cast<Index>(cells.size()), 64);
  const Index goal_cell = ws.cell_at(0.45, 0.2);
  for (const auto& g : cells) {
    const auto e = arm.end_effector(g.q_rad);
    ASSERT_EQ(ws.cell_at(e[0], e[1]), goal_cell);
  }
}

}  // namespace
}  // namespace hfgrid
