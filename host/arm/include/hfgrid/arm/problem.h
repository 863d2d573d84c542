// An arm planning problem as one library call (`hfgrid arm`, the Python module): the arm and its
// workspace in, the conservative C-space, the goal cells, the plan and the end-effector path out
// (Connolly & Grupen 1993, §2, Figs. 2-5; docs/paper-figures.md).
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "hfgrid/arm/cspace.h"
#include "hfgrid/arm/model.h"
#include "hfgrid/arm/plan.h"
#include "hfgrid/arm/workspace.h"

namespace hfgrid {

/// A planar arm in a 2-D workspace, or the spatial arm among 3-D obstacles (exactly one set).
struct ArmProblem {
  std::optional<PlanarArm> planar;
  Workspace2D workspace_2d;  ///< with `planar`
  std::optional<SpatialArm> spatial;
  Workspace3D workspace_3d;         ///< with `spatial`
  std::vector<Index> cspace_cells;  ///< cells per joint axis (one value: every axis)
  std::vector<double> start_rad;    ///< start configuration
  /// Exactly one goal: a configuration, an end-effector point in the plane (planar), or an
  /// end-effector cube of side goal_size_m around a point (spatial), metres.
  std::optional<std::vector<double>> goal_joints_rad;
  std::optional<std::array<double, 2>> goal_xy_m;
  std::optional<std::array<double, 3>> goal_xyz_m;
  double goal_size_m = 0.02;
  ArmPlanParams plan;
};

struct ArmSolution {
  ArmCSpace cspace;
  std::vector<GoalConfig> goal_cells;  ///< before plan_arm drops the occupied ones
  ArmPlanResult plan;
  /// The end effector along plan.joint_path: (x, y) planar, (x, y, z) spatial, metres.
  std::vector<std::vector<double>> effector_path_m;
};

/// Builds the C-space, finds the goal cells and plans. `on_cspace`, when set, sees the C-space as
/// soon as it is built (to report or save it before planning). InputError for a problem that is
/// not exactly one arm with one goal, an unreachable end-effector goal ("no configuration of the
/// arm puts the end effector there"), and plan_arm's InputErrors.
ArmSolution solve_arm_problem(const ArmProblem& problem,
                              const std::function<void(const ArmCSpace&)>& on_cspace = {});

/// Writes PREFIX_cspace.png, PREFIX_workspace.png (`frames` arm poses along the path) and
/// PREFIX_joints.png. `cspace_scale` 0: about 512 pixels on the C-space's larger axis.
void write_arm_pictures(const std::string& prefix, const ArmProblem& problem, const ArmSolution& solution,
                        int frames, int cspace_scale);

}  // namespace hfgrid
