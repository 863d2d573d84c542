// Arm planning: every configuration along a returned path checked by exact geometry, the path
// ends at a goal configuration, a route only through theta = +-pi, and "no path".
#include <gtest/gtest.h>

#include "hfgrid/arm/plan.h"
#include "hfgrid/core/error.h"
#include "test_arm_helpers.h"

namespace hfgrid {
namespace {

std::vector<bool> periodic_of(const ArmCSpace& cs) {
  std::vector<bool> p;
  for (const auto& a : cs.axes) p.push_back(a.range.full);
  return p;
}

// Exact check of every configuration along the path, 0.002 rad apart.
template <class Collides>
void expect_collision_free(const ArmCSpace& cs, const ArmPlanResult& r, const Collides& collides) {
  const auto dense = densify_joint_path(r.joint_path, periodic_of(cs), 0.002);
  ASSERT_GT(dense.size(), 2u);
  for (std::size_t i = 0; i < dense.size(); ++i) {
    ASSERT_FALSE(collides(dense[i])) << "configuration " << i << " of " << dense.size() << " collides";
    for (std::size_t j = 0; j < dense[i].size(); ++j) ASSERT_TRUE(cs.axes[j].range.contains(dense[i][j]));
  }
}

PlanarArm two_link() { return PlanarArm{{0.5, 0.3}, {0.04, 0.03}, {0.0, 0.0}, {JointRange{}, JointRange{}}}; }

TEST(ArmPlan, OnlyRouteCrossesThetaPi) {
  // A wall along +x right next to the base: link 1 can never pass q1 = 0.
  const auto ws = test::make_workcell(100, 100, 0.02, {-1.0, -1.0}, {{0.12, -0.04, 0.96, 0.04}});
  const auto arm = two_link();
  const auto cs = build_planar_cspace(arm, ws, {96});
  for (double q2 = -kPi; q2 < kPi; q2 += 0.05) EXPECT_TRUE(planar_config_collides(arm, ws, {0.0, q2}));
  const std::vector<double> start{kPi / 2, 0.3}, goal{-kPi / 2, -0.3};
  const auto r = plan_arm(cs, start, {joint_goal(cs, goal)});
  ASSERT_TRUE(r.reachable) << r.reason;
  ASSERT_TRUE(r.reached) << r.reason;
  expect_collision_free(cs, r,
                        [&](const std::vector<double>& q) { return planar_config_collides(arm, ws, q); });
  EXPECT_EQ(r.joint_path.front(), start);
  EXPECT_EQ(r.joint_path.back(), goal);
  // Joint 1 goes through +-pi: a step whose raw difference exceeds pi (the short way round wraps).
  bool wrapped = false;
  for (std::size_t i = 1; i < r.joint_path.size(); ++i)
    wrapped = wrapped || std::abs(r.joint_path[i][0] - r.joint_path[i - 1][0]) > kPi;
  EXPECT_TRUE(wrapped);
}

TEST(ArmPlan, NoPathBetweenComponents) {
  // Walls along +x and -x: the upper and lower half-planes of link 1 are separate components.
  const auto ws = test::make_workcell(100, 100, 0.02, {-1.0, -1.0},
                                      {{0.12, -0.04, 0.96, 0.04}, {-0.96, -0.04, -0.12, 0.04}});
  const auto arm = two_link();
  const auto cs = build_planar_cspace(arm, ws, {96});
  const std::vector<double> start{kPi / 2, 0.3}, goal{-kPi / 2, -0.3};
  const auto r = plan_arm(cs, start, {joint_goal(cs, goal)});
  EXPECT_FALSE(r.reachable);
  EXPECT_FALSE(r.reached);
  EXPECT_NE(r.reason.find("no path"), std::string::npos) << r.reason;
  // An end-effector goal below the base: both elbow solutions have link 1 in the lower half.
  const auto cells = planar_goal_cells(cs, arm, ws, {0.0, -0.6});
  ASSERT_FALSE(cells.empty());
  const auto r2 = plan_arm(cs, start, cells);
  EXPECT_FALSE(r2.reachable);
  // From the lower half it is reachable.
  const auto r3 = plan_arm(cs, {-2.0, 0.5}, cells);
  EXPECT_TRUE(r3.reachable && r3.reached) << r3.reason;
}

TEST(ArmPlan, BadStartsAndGoalsAreInputErrors) {
  const auto ws = test::make_workcell(100, 100, 0.02, {-1.0, -1.0}, {{0.12, -0.04, 0.96, 0.04}});
  const auto arm = two_link();
  const auto cs = build_planar_cspace(arm, ws, {64});
  const std::vector<double> free_q{kPi / 2, 0.3}, blocked_q{0.0, 0.0};
  ASSERT_TRUE(planar_config_collides(arm, ws, blocked_q));
  EXPECT_THROW(plan_arm(cs, blocked_q, {joint_goal(cs, free_q)}), InputError);  // start in an obstacle
  EXPECT_THROW(plan_arm(cs, free_q, {joint_goal(cs, blocked_q)}), InputError);  // the only goal inaccessible
  EXPECT_THROW(plan_arm(cs, {0.1}, {joint_goal(cs, free_q)}), InputError);      // wrong arity
  const auto lim = build_planar_cspace(
      PlanarArm{{0.5, 0.3}, {0.04, 0.03}, {0.0, 0.0}, {JointRange::limited(0.5, 2.5), JointRange{}}}, ws,
      {32});
  EXPECT_THROW(joint_goal(lim, {-1.0, 0.0}), InputError);  // outside joint 1's range
}

TEST(ArmPlan, TwoLinkEndEffectorGoalForEveryK) {
  const auto ws = test::make_workcell(100, 100, 0.02, {-1.0, -1.0},
                                      {{0.55, 0.15, 0.75, 0.4},
                                       {-0.35, 0.6, -0.1, 0.8},
                                       {-0.85, -0.35, -0.6, 0.05},
                                       {0.15, -0.8, 0.45, -0.6}});
  PlanarArm arm{{0.5, 0.4}, {0.05, 0.04}, {0.0, 0.0}, {JointRange{}, JointRange{}}};
  const auto cs = build_planar_cspace(arm, ws, {128});
  const std::array<double, 2> goal{0.75, -0.3};
  const auto cells = planar_goal_cells(cs, arm, ws, goal);
  std::vector<ArmPlanResult> results;
  for (double k : {0.0, 0.5, 1.0}) {
    ArmPlanParams pp;
    pp.mix = BoundaryMix::Mixed;
    pp.k = k;
    const auto r = plan_arm(cs, {2.5, -0.5}, cells, pp);
    ASSERT_TRUE(r.reachable && r.reached) << "k " << k << ": " << r.reason;
    expect_collision_free(cs, r,
                          [&](const std::vector<double>& q) { return planar_config_collides(arm, ws, q); });
    const auto e = arm.end_effector(r.joint_path.back());
    EXPECT_EQ(ws.cell_at(e[0], e[1]), ws.cell_at(goal[0], goal[1])) << "k " << k;
    results.push_back(r);
  }
  EXPECT_NE(results[0].joint_path, results[2].joint_path);
}

TEST(ArmPlan, ThreeLinkEndEffectorGoal) {
  const auto ws =
      test::make_workcell(50, 50, 0.04, {-1.0, -1.0}, {{0.45, 0.2, 0.65, 0.45}, {-0.75, -0.5, -0.55, 0.0}});
  PlanarArm arm{{0.4, 0.3, 0.2}, {0.05, 0.04, 0.03}, {0.0, 0.0}, {JointRange{}, JointRange{}, JointRange{}}};
  const auto cs = build_planar_cspace(arm, ws, {40});
  const auto cells = planar_goal_cells(cs, arm, ws, {0.1, -0.6});
  const auto r = plan_arm(cs, {1.8, 0.4, 0.3}, cells);
  ASSERT_TRUE(r.reachable && r.reached) << r.reason;
  EXPECT_GT(r.goal_cells, 10);
  expect_collision_free(cs, r,
                        [&](const std::vector<double>& q) { return planar_config_collides(arm, ws, q); });
}

TEST(ArmPlan, SpatialArmAroundABox) {
  auto ws =
      Workspace3D::from_boxes({{{-2, -2, -0.2}, {2, 2, -0.05}}, {{0.35, -0.25, -0.05}, {0.6, 0.25, 0.7}}});
  SpatialArm arm;
  arm.column_m = 0.3;
  arm.lengths_m = {0.45, 0.4};
  arm.widths_m = {0.08, 0.05, 0.04};
  const auto cs = build_spatial_cspace(arm, ws, {36});
  // From one side of the box to the other, the end effector low behind it.
  const std::vector<double> start{-1.2, 0.3, -0.6};
  const std::array<double, 3> goal{0.2, 0.6, 0.2};
  const auto cells = spatial_goal_cells(cs, arm, ws, goal, 0.02);
  const auto r = plan_arm(cs, start, cells);
  ASSERT_TRUE(r.reachable && r.reached) << r.reason;
  expect_collision_free(cs, r, [&](const std::vector<double>& q) {
    return spatial_config_collides(arm, ws, {q[0], q[1], q[2]});
  });
  const auto e = arm.end_effector({r.joint_path.back()[0], r.joint_path.back()[1], r.joint_path.back()[2]});
  for (int a = 0; a < 3; ++a) EXPECT_LE(std::abs(e[a] - goal[a]), 0.01 + 1e-12);
}

}  // namespace
}  // namespace hfgrid
