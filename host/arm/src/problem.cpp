// An arm planning problem as one call (problem.h).
#include "hfgrid/arm/problem.h"

#include <algorithm>

#include "hfgrid/arm/render.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/png_image.h"

namespace hfgrid {

ArmSolution solve_arm_problem(const ArmProblem& p, const std::function<void(const ArmCSpace&)>& on_cspace) {
  if (p.planar.has_value() == p.spatial.has_value())
    throw InputError("arm problem: give exactly one of a planar and a spatial arm");
  const int goals = p.goal_joints_rad.has_value() + p.goal_xy_m.has_value() + p.goal_xyz_m.has_value();
  if (goals != 1) throw InputError("arm problem: give exactly one goal");
  if (p.planar && p.goal_xyz_m)
    throw InputError("--goal-xyz: for the spatial arm; a planar arm takes --goal-xy");
  if (p.spatial && p.goal_xy_m)
    throw InputError("--goal-xy: for a planar arm; a spatial arm takes --goal-xyz");
  ArmSolution s;
  s.cspace = p.planar ? build_planar_cspace(*p.planar, p.workspace_2d, p.cspace_cells)
                      : build_spatial_cspace(*p.spatial, p.workspace_3d, p.cspace_cells);
  if (on_cspace) on_cspace(s.cspace);
  if (p.goal_joints_rad)
    s.goal_cells = {joint_goal(s.cspace, *p.goal_joints_rad)};
  else if (p.goal_xy_m)
    s.goal_cells = planar_goal_cells(s.cspace, *p.planar, p.workspace_2d, *p.goal_xy_m);
  else
    s.goal_cells = spatial_goal_cells(s.cspace, *p.spatial, p.workspace_3d, *p.goal_xyz_m, p.goal_size_m);
  if (s.goal_cells.empty())
    throw InputError(std::string(p.spatial ? "--goal-xyz" : "--goal-xy") +
                     ": no configuration of the arm puts the end effector there (out of reach)");
  s.plan = plan_arm(s.cspace, p.start_rad, s.goal_cells, p.plan);
  for (const auto& q : s.plan.joint_path) {
    if (p.planar) {
      const auto e = p.planar->end_effector(q);
      s.effector_path_m.push_back({e[0], e[1]});
    } else {
      const auto e = p.spatial->end_effector({q[0], q[1], q[2]});
      s.effector_path_m.push_back({e[0], e[1], e[2]});
    }
  }
  return s;
}

void write_arm_pictures(const std::string& prefix, const ArmProblem& p, const ArmSolution& s, int frames,
                        int cspace_scale) {
  const ArmCSpace& cs = s.cspace;
  const ArmPlanResult& r = s.plan;
  const int cscale =
      cspace_scale > 0
          ? cspace_scale
          : static_cast<int>(std::max<Index>(1, 512 / std::max(cs.axes[0].cells, cs.axes[1].cells)));
  write_png(prefix + "_cspace.png",
            render_arm_cspace(cs, r.grid, r.joint_path, cscale, r.dropped_goal_cells));
  if (p.planar) {
    const Index ext =
        std::max(p.workspace_2d.grid().shape().extent(0), p.workspace_2d.grid().shape().extent(1));
    const int wscale = static_cast<int>(std::max<Index>(1, 640 / ext));
    write_png(prefix + "_workspace.png",
              render_planar_workspace(p.workspace_2d, *p.planar, r.joint_path, frames, wscale, p.goal_xy_m));
  } else {
    write_png(prefix + "_workspace.png",
              render_spatial_workspace(p.workspace_3d, *p.spatial, r.joint_path, frames, 480, p.goal_xyz_m));
  }
  write_png(prefix + "_joints.png", render_joint_plot(cs, r.joint_path, 800, 300));
}

}  // namespace hfgrid
