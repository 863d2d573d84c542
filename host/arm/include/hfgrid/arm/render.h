// Pictures of arm plans (the paper's Figs. 2-5), 8-bit RGB images for write_png (png_image.h):
//  - the C-space with its obstacles (black), goal cells (red) and the path (magenta; green disc
//    at the start, blue at the end): joint 1 to the right, joint 2 upwards, cells of
//    `scale` pixels; a 3-D C-space is projected along joint 3 (grey = the fraction of joint-3
//    cells that are occupied, red where any goal cell lies) — Fig. 2, Fig. 3 top row;
//  - the workspace with the arm drawn at frames along the path (light to dark blue from start to
//    end) and the end-effector trajectory (orange) — Fig. 3 bottom row, Fig. 4; the spatial arm
//    as a top view (x right, y up) beside a side view (x right, z up);
//  - the joint angles over the path (time = joint-space arc length, left to right; angles from
//    -pi at the bottom to pi at the top, grid lines every pi/2; joint 1 red, 2 green, 3 blue;
//    a wrap through +-pi is drawn as a jump) — Fig. 5.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "hfgrid/arm/cspace.h"
#include "hfgrid/core/image.h"

namespace hfgrid {

using JointPath = std::vector<std::vector<double>>;

/// `dropped_goals`: goal cells inside C-space obstacles, drawn dark red (inaccessible, Fig. 2).
Image render_arm_cspace(const ArmCSpace& cs, const Grid& cells_with_goals, const JointPath& path, int scale,
                        const std::vector<Index>& dropped_goals = {});
Image render_planar_workspace(const Workspace2D& ws, const PlanarArm& arm, const JointPath& path, int frames,
                              int scale, std::optional<std::array<double, 2>> goal_m = std::nullopt);
Image render_spatial_workspace(const Workspace3D& ws, const SpatialArm& arm, const JointPath& path,
                               int frames, int panel_px,
                               std::optional<std::array<double, 3>> goal_m = std::nullopt);
Image render_joint_plot(const ArmCSpace& cs, const JointPath& path, int width_px, int height_px);

}  // namespace hfgrid
