// Configuration spaces of arms (Connolly & Grupen 1993, §2 and Fig. 1): one grid axis per joint
// (joint 1 = axis 0, the fastest-varying), each joint's range cut into equal cells; a joint
// without limits is a periodic axis over [-pi, pi).
//
// Conservative construction. A C-space cell is the box of configurations q = q_c + e with
// |e_j| <= d_j (d_j the half-cell width of joint j, radians; q_c the centre). It is marked free
// only if the arm is free at every configuration of the box. The bound: going from q_c to q one
// joint at a time (the last joint first), changing joint j by e_j rotates every point distal to
// it about joint j's axis, which moves a point at distance rho from that axis by
// 2 rho sin(|e_j|/2) <= rho d_j. rho is at most the length of the chain from joint j to the point
// (triangle inequality), whatever the other joints. So a point at arc length s along link k
// (s from joint k) moves by at most
//   sweep_k(s) = sum_{j <= k} (c_jk + s) d_j,   c_jk = L_j + ... + L_{k-1} (the chain from j to k)
// (for the spatial arm: the yaw axis passes through the shoulder, so the column does not count).
// Every point of link k at any q in the cell lies within w_k/2 + sweep_k(s) of the point at s on
// the link's axis at q_c. The link is therefore free over the cell if
//   clearance(P_k(s; q_c)) > w_k/2 + sweep_k(s)   for every s in [0, L_k],
// with the workspace's clearance lower bound (arm/workspace.h). The test is run by sphere
// tracing along the link: clearance is 1-Lipschitz and sweep_k grows with slope sum_{j<=k} d_j,
// so a clearance surplus m at s covers [s, s + m / (1 + sum_j d_j)) and the next test is there; a
// surplus below `min_step` of the workspace resolution marks the cell occupied (conservative).
//
// Link k depends on joints 1..k only: link 1 is tested once per joint-1 cell, link 2 once per
// (q1, q2) cell, link 3 per C-space cell (OpenMP over the outer cells).
#pragma once

#include <array>
#include <optional>
#include <span>
#include <vector>

#include "hfgrid/arm/model.h"
#include "hfgrid/arm/workspace.h"
#include "hfgrid/core/grid.h"

namespace hfgrid {

/// One C-space axis: joint range and cell count. Cell i covers
/// [lo + i step, lo + (i + 1) step); continuous coordinate x is the angle lo + (x + 0.5) step.
struct CSpaceAxis {
  JointRange range;
  Index cells = 0;

  double step_rad() const { return range.width_rad() / static_cast<double>(cells); }
  double angle(double x) const;           ///< wrapped to [-pi, pi) for a full joint
  double coordinate(double q_rad) const;  ///< the inverse (full joints: q wrapped first)
  Index cell(double q_rad) const;         ///< -1 outside a limited range
};

struct ArmCSpace {
  std::vector<CSpaceAxis> axes;
  Grid grid;             ///< DirichletObstacle where the arm may touch an obstacle, Free elsewhere
  double seconds = 0.0;  ///< wall time of the construction

  int dims() const { return static_cast<int>(axes.size()); }
  /// Joint angles at a point in continuous C-space cell coordinates.
  std::vector<double> config(std::span<const double> x) const;
  /// The centre configuration of a cell.
  std::vector<double> cell_centre(Index cell) const;
  /// The cell holding a configuration; InputError (naming `what`) outside a joint's range.
  Index cell_of(const std::vector<double>& q_rad, const std::string& what) const;
  /// Half-cell widths d_j (radians).
  std::vector<double> half_widths_rad() const;
};

/// Build parameters.
struct CSpaceParams {
  double min_step = 0.02;  ///< smallest sphere-tracing step, in workspace cells (voxels; boxes: of 1 mm)
};

/// The C-space axes of joints with `cells` cells each (one count, or one per joint).
std::vector<CSpaceAxis> make_axes(const std::vector<JointRange>& ranges, const std::vector<Index>& cells);

ArmCSpace build_planar_cspace(const PlanarArm& arm, const Workspace2D& ws, const std::vector<Index>& cells,
                              const CSpaceParams& params = {});
ArmCSpace build_spatial_cspace(const SpatialArm& arm, const Workspace3D& ws, const std::vector<Index>& cells,
                               const CSpaceParams& params = {});

/// A goal cell and a configuration inside it that reaches the goal.
struct GoalConfig {
  Index cell = -1;
  std::vector<double> q_rad;
};

/// Goal cells of an end-effector position: every C-space cell holding a configuration whose end
/// effector lies in the workspace cell of `goal_m` (both elbow solutions of a 2-link arm, a
/// 3-link arm's self-motion set), with that configuration. Each candidate cell (its centre's end
/// effector within the tip sweep of the goal cell) is searched on a lattice of k^n sub-cell
/// configurations, the centre first, with k odd and large enough that neighbouring lattice
/// points move the end effector by at most half a workspace cell (k <= 9). Cells marked occupied
/// are included (the caller drops them). InputError when the goal is outside the map.
std::vector<GoalConfig> planar_goal_cells(const ArmCSpace& cs, const PlanarArm& arm, const Workspace2D& ws,
                                          std::array<double, 2> goal_m);
/// The same for the spatial arm; the goal's workspace cell is its voxel, or for a box workspace
/// the cube of side `cube_m` centred on the goal.
std::vector<GoalConfig> spatial_goal_cells(const ArmCSpace& cs, const SpatialArm& arm, const Workspace3D& ws,
                                           std::array<double, 3> goal_m, double cube_m);

/// The end effector's largest displacement within one C-space cell (the sweep bound at the tip).
double planar_tip_sweep_m(const ArmCSpace& cs, const PlanarArm& arm);
double spatial_tip_sweep_m(const ArmCSpace& cs, const SpatialArm& arm);

/// Exact collision tests of one configuration: the distance from each link's axis segment to
/// every occupied cell (a closed square or cube) near it, minimised exactly over the segment (the
/// distance to a convex set is convex along a segment: golden-section search to 1e-15 of the
/// link), compared with the link radius; a planar link leaving the map collides. The reference
/// the tests and path checks use, independent of the clearance bound.
bool planar_config_collides(const PlanarArm& arm, const Workspace2D& ws, const std::vector<double>& q_rad);
bool spatial_config_collides(const SpatialArm& arm, const Workspace3D& ws,
                             const std::array<double, 3>& q_rad);

/// The minimum distance between the segment a-b and the box [lo, hi] (exact up to rounding).
double segment_box_distance(const std::array<double, 3>& a, const std::array<double, 3>& b,
                            const std::array<double, 3>& lo, const std::array<double, 3>& hi);

}  // namespace hfgrid
