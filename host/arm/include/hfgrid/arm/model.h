// Robot arms whose configuration spaces hfgrid plans in (Connolly & Grupen 1993, §2, Figs. 1-5).
//
// Frames and units (docs/paper-figures.md): the workspace is metric, x to the right, y up (and z
// up for the spatial arm); lengths in metres, joint angles in radians, counter-clockwise from the
// previous link (the first from +x).
//
//  - PlanarArm: n = 2 or 3 revolute links in the plane. Joint i sits at the end of link i - 1
//    (joint 1 at the base); link i points at the absolute angle a_i = q_1 + ... + q_i, so
//    p_i = p_{i-1} + L_i (cos a_i, sin a_i) (Craig, "Introduction to Robotics", 3rd ed., §3.6,
//    the planar RRR arm).
//  - SpatialArm: base yaw + two pitch joints, like the first three joints of the PUMA-type P-50
//    of the paper's Fig. 4. A vertical column of height H carries the shoulder; q1 is the yaw
//    about +z (CCW seen from above, 0 along +x), q2 the upper arm's elevation above the
//    horizontal plane, q3 the forearm's pitch relative to the upper arm (Spong, Hutchinson &
//    Vidyasagar, "Robot Modeling and Control", §3.3.1, the elbow manipulator):
//      shoulder s = b + (0, 0, H),
//      elbow    e = s + L2 (cos q2 cos q1, cos q2 sin q1, sin q2),
//      wrist    w = e + L3 (cos(q2+q3) cos q1, cos(q2+q3) sin q1, sin(q2+q3)).
//
// Link geometry: every link is a capsule, the set of points within width/2 of the segment between
// its joints (width 0: a line segment). Self-collision is not modelled (planar links move in
// parallel planes, as for the paper's planar arms).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "hfgrid/core/grid.h"  // parse_number_list

namespace hfgrid {

inline constexpr double kPi = 3.14159265358979323846;

/// The range of one revolute joint: a limited interval [lo, hi] (radians), or full rotation over
/// [-pi, pi) (a periodic C-space axis).
struct JointRange {
  bool full = true;
  double lo_rad = -kPi, hi_rad = kPi;

  static JointRange full_rotation() { return {}; }
  static JointRange limited(double lo_rad, double hi_rad);  ///< InputError unless lo < hi, within [-2pi, 2pi]
  double width_rad() const { return hi_rad - lo_rad; }
  /// true when `q_rad` (wrapped to [-pi, pi) for a full joint) lies in the range.
  bool contains(double q_rad) const;
};

/// Wraps an angle to [-pi, pi).
double wrap_angle(double q_rad);

struct PlanarArm {
  std::vector<double> lengths_m;  ///< L_1..L_n, n = 2 or 3
  std::vector<double> widths_m;   ///< capsule diameters, one per link (0: a segment)
  std::array<double, 2> base_m{0.0, 0.0};
  std::vector<JointRange> joints;  ///< one per link

  int dof() const { return static_cast<int>(lengths_m.size()); }
  /// Throws InputError naming the field when the arm is malformed.
  void validate() const;
  /// The joint positions p_0 (the base) .. p_n (the end effector), metres.
  std::vector<std::array<double, 2>> joint_positions(const std::vector<double>& q_rad) const;
  std::array<double, 2> end_effector(const std::vector<double>& q_rad) const;
};

struct SpatialArm {
  double column_m = 0.0;              ///< H, base to shoulder
  std::array<double, 2> lengths_m{};  ///< L2 (upper arm), L3 (forearm)
  std::array<double, 3> widths_m{};   ///< capsule diameters: column, upper arm, forearm
  std::array<double, 3> base_m{0.0, 0.0, 0.0};
  std::array<JointRange, 3> joints{};

  void validate() const;
  /// base, shoulder, elbow, wrist (the end effector), metres.
  std::array<std::array<double, 3>, 4> joint_positions(const std::array<double, 3>& q_rad) const;
  std::array<double, 3> end_effector(const std::array<double, 3>& q_rad) const;
};

/// Parses joint ranges: one entry per joint, each `full` or `LO:HI` (radians), comma-separated,
/// e.g. "full,-2.5:2.5".
std::vector<JointRange> parse_joint_ranges(const std::string& text, int joints, const std::string& what);

}  // namespace hfgrid
