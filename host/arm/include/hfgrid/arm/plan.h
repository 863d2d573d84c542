// Planning for arms: the planner's harmonic field and streamlines (planner.h) on the arm's
// conservative C-space (arm/cspace.h, periodic on joints without limits), turned back into a
// joint-space path and its Cartesian end-effector trajectory.
//
// The joint path is: the start configuration, the streamline from the start cell's centre (the
// segment between them lies inside the start cell, which is free), and finally the goal
// configuration of the goal cell the streamline entered: again a segment inside one free cell. So every
// configuration along the path, interpolated linearly between points (angles the short way round on periodic
// joints), lies in free C-space cells and hence is collision-free.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "hfgrid/arm/cspace.h"
#include "hfgrid/core/field.h"
#include "hfgrid/planner/planner.h"

namespace hfgrid {

struct ArmPlanParams {
  BoundaryMix mix = BoundaryMix::Dirichlet;
  double k = 0.5;  ///< eq. (9), with BoundaryMix::Mixed
  StreamlineParams streamline;
};

struct ArmPlanResult {
  bool reachable = false;
  bool reached = false;
  std::string reason;
  Index escapes = 0;
  Index goal_cells = 0;                         ///< goal cells placed (free ones)
  std::vector<Index> dropped_goal_cells;        ///< their cells
  Index goal_cells_dropped = 0;                 ///< goal cells in C-space obstacles (inaccessible, Fig. 2)
  std::vector<std::vector<double>> joint_path;  ///< radians, full joints wrapped to [-pi, pi)
  double field_s = 0.0;                         ///< seconds
  double plan_s = 0.0;                          ///< seconds: field + query
  Grid grid;                                    ///< the C-space with the goal cells marked
};

/// Plans from `start_rad` to the goal cells, each with a goal configuration inside it (a joint
/// goal: one cell; arm/cspace.h for end-effector goals). InputError when the start lies outside
/// the joint ranges or in an occupied cell, or when no goal cell is free.
ArmPlanResult plan_arm(const ArmCSpace& cs, const std::vector<double>& start_rad,
                       const std::vector<GoalConfig>& goals, const ArmPlanParams& params = {});
/// The goal of a joint-space target (InputError outside the joint ranges).
GoalConfig joint_goal(const ArmCSpace& cs, const std::vector<double>& goal_rad);

/// The configurations along a joint path at most `step_rad` apart (linear interpolation, the
/// short way round on the `periodic` joints).
std::vector<std::vector<double>> densify_joint_path(const std::vector<std::vector<double>>& path,
                                                    const std::vector<bool>& periodic, double step_rad);

}  // namespace hfgrid
