// Conservative C-space construction for planar and spatial arms (arm/cspace.h).
#include "hfgrid/arm/cspace.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hfgrid/core/error.h"
#include "hfgrid/core/input_limits.h"
#include "hfgrid/core/stopwatch.h"

namespace hfgrid {

namespace {

using V3 = std::array<double, 3>;

// Sphere tracing of one link (arm/cspace.h): the link's axis runs from p0 along the unit `dir`
// for `len` metres; every point at arc s must have clearance > rad + sweep0 + slope s.
template <class Clearance, class P>
bool link_free(const Clearance& clearance, const P& p0, const P& dir, double len, double rad, double sweep0,
               double slope, double min_step_m) {
  double s = 0.0;
  P p = p0;
  while (true) {
    for (std::size_t a = 0; a < p.size(); ++a) p[a] = p0[a] + s * dir[a];
    const double surplus = clearance(p) - rad - sweep0 - slope * s;
    if (!(surplus > 0.0)) return false;
    const double t = surplus / (1.0 + slope);
    if (s + t > len) return true;
    if (t < min_step_m) return false;
    s += t;
  }
}

std::vector<Index> expand_cells(const std::vector<Index>& cells, int dof) {
  if (cells.size() == 1) return std::vector<Index>(static_cast<std::size_t>(dof), cells[0]);
  if (static_cast<int>(cells.size()) != dof)
    throw InputError("--cspace-res: needs one count or one per joint (" + std::to_string(dof) + ")");
  return cells;
}

GridShape shape_of(const std::vector<CSpaceAxis>& axes) {
  std::vector<Index> ext;
  std::vector<bool> per;
  for (const auto& a : axes) {
    ext.push_back(a.cells);
    per.push_back(a.range.full);
  }
  check_cell_limit("--cspace-res", 0, ext, default_input_limits());
  return GridShape(ext, per);
}

}  // namespace

double CSpaceAxis::angle(double x) const {
  const double q = range.lo_rad + (x + 0.5) * step_rad();
  return range.full ? wrap_angle(q) : q;
}

double CSpaceAxis::coordinate(double q_rad) const {
  const double q = range.full ? wrap_angle(q_rad) : q_rad;
  return (q - range.lo_rad) / step_rad() - 0.5;
}

Index CSpaceAxis::cell(double q_rad) const {
  if (!range.contains(q_rad)) return -1;
  const double f = std::floor(coordinate(q_rad) + 0.5);
  return std::clamp<Index>(static_cast<Index>(f), 0, cells - 1);  // hi itself: the last cell
}

std::vector<double> ArmCSpace::config(std::span<const double> x) const {
  std::vector<double> q(axes.size());
  for (std::size_t i = 0; i < axes.size(); ++i) q[i] = axes[i].angle(x[i]);
  return q;
}

std::vector<double> ArmCSpace::cell_centre(Index cell) const {
  const Coord c = grid.shape().coord(cell);
  std::vector<double> x(c.begin(), c.end());
  return config(x);
}

Index ArmCSpace::cell_of(const std::vector<double>& q_rad, const std::string& what) const {
  if (q_rad.size() != axes.size())
    throw InputError(what + ": needs " + std::to_string(axes.size()) + " joint angles, got " +
                     std::to_string(q_rad.size()));
  Coord c(axes.size());
  for (std::size_t i = 0; i < axes.size(); ++i) {
    const Index k = axes[i].cell(q_rad[i]);
    if (k < 0)
      throw InputError(what + ": joint " + std::to_string(i + 1) + " angle " + std::to_string(q_rad[i]) +
                       " rad lies outside its range [" + std::to_string(axes[i].range.lo_rad) + ", " +
                       std::to_string(axes[i].range.hi_rad) + "]");
    c[i] = k;
  }
  return grid.shape().index(c);
}

std::vector<double> ArmCSpace::half_widths_rad() const {
  std::vector<double> d;
  for (const auto& a : axes) d.push_back(0.5 * a.step_rad());
  return d;
}

std::vector<CSpaceAxis> make_axes(const std::vector<JointRange>& ranges, const std::vector<Index>& cells) {
  const auto n = expand_cells(cells, static_cast<int>(ranges.size()));
  std::vector<CSpaceAxis> axes;
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    if (n[i] < 2 || n[i] > 4096)
      throw InputError("--cspace-res: " + std::to_string(n[i]) + " cells for joint " + std::to_string(i + 1) +
                       ": must lie in [2, 4096]");
    axes.push_back({ranges[i], n[i]});
  }
  return axes;
}

ArmCSpace build_planar_cspace(const PlanarArm& arm, const Workspace2D& ws, const std::vector<Index>& cells,
                              const CSpaceParams& params) {
  arm.validate();
  const auto t0 = SteadyClock::now();
  const int n = arm.dof();
  ArmCSpace cs;
  cs.axes = make_axes(arm.joints, cells);
  cs.grid = Grid(shape_of(cs.axes), CellKind::Free);
  const auto d = cs.half_widths_rad();
  const auto& L = arm.lengths_m;
  std::array<double, 3> rad{};
  for (int k = 0; k < n; ++k)
    rad[static_cast<std::size_t>(k)] = 0.5 * arm.widths_m[static_cast<std::size_t>(k)];
  const double min_step_m = params.min_step * ws.resolution_m();
  using P2 = std::array<double, 2>;
  auto clr = [&ws](const P2& p) { return ws.clearance_m(p[0], p[1]); };
  // sweep_k(s) = sum_{j<=k} (c_jk + s) d_j (arm/cspace.h): sweep0 = sum c_jk d_j, slope = sum d_j.
  const double slope1 = d[0], slope2 = d[0] + d[1];
  const double sweep0_2 = L[0] * d[0];
  const Index n1 = cs.axes[0].cells, n2 = cs.axes[1].cells;
  std::vector<double> q1(static_cast<std::size_t>(n1)), q2(static_cast<std::size_t>(n2));
  for (Index i = 0; i < n1; ++i) q1[static_cast<std::size_t>(i)] = cs.axes[0].angle(static_cast<double>(i));
  for (Index i = 0; i < n2; ++i) q2[static_cast<std::size_t>(i)] = cs.axes[1].angle(static_cast<double>(i));

  std::vector<char> free1(static_cast<std::size_t>(n1));
#pragma omp parallel for schedule(dynamic, 8)
  for (Index i1 = 0; i1 < n1; ++i1) {
    const double a1 = q1[static_cast<std::size_t>(i1)];
    const P2 dir{std::cos(a1), std::sin(a1)};
    free1[static_cast<std::size_t>(i1)] =
        link_free(clr, arm.base_m, dir, L[0], rad[0], 0.0, slope1, min_step_m);
  }
  // Link 2 per (q1, q2) cell; the elbow-to-wrist point p2 is kept for link 3.
  const Index n12 = n1 * n2;
  std::vector<char> free12(static_cast<std::size_t>(n12));
  std::vector<P2> p2(n == 3 ? static_cast<std::size_t>(n12) : 0);
  std::vector<double> a2s(n == 3 ? static_cast<std::size_t>(n12) : 0);
#pragma omp parallel for schedule(dynamic, 256)
  for (Index c = 0; c < n12; ++c) {
    const Index i1 = c % n1, i2 = c / n1;
    const double a1 = q1[static_cast<std::size_t>(i1)];
    const double a2 = a1 + q2[static_cast<std::size_t>(i2)];
    const P2 p1{arm.base_m[0] + L[0] * std::cos(a1), arm.base_m[1] + L[0] * std::sin(a1)};
    const P2 dir{std::cos(a2), std::sin(a2)};
    const bool f = free1[static_cast<std::size_t>(i1)] &&
                   link_free(clr, p1, dir, L[1], rad[1], sweep0_2, slope2, min_step_m);
    free12[static_cast<std::size_t>(c)] = f;
    if (n == 3) {
      p2[static_cast<std::size_t>(c)] = {p1[0] + L[1] * dir[0], p1[1] + L[1] * dir[1]};
      a2s[static_cast<std::size_t>(c)] = a2;
    }
  }
  auto& g = cs.grid.cells();
  if (n == 2) {
    for (Index c = 0; c < n12; ++c)
      if (!free12[static_cast<std::size_t>(c)]) g[static_cast<std::size_t>(c)] = CellKind::DirichletObstacle;
  } else {
    const Index n3 = cs.axes[2].cells;
    std::vector<double> q3(static_cast<std::size_t>(n3));
    for (Index i = 0; i < n3; ++i) q3[static_cast<std::size_t>(i)] = cs.axes[2].angle(static_cast<double>(i));
    const double slope3 = d[0] + d[1] + d[2];
    const double sweep0_3 = (L[0] + L[1]) * d[0] + L[1] * d[1];
#pragma omp parallel for schedule(dynamic, 64)
    for (Index c = 0; c < n12; ++c) {
      const bool f12 = free12[static_cast<std::size_t>(c)];
      for (Index i3 = 0; i3 < n3; ++i3) {
        bool f = f12;
        if (f) {
          const double a3 = a2s[static_cast<std::size_t>(c)] + q3[static_cast<std::size_t>(i3)];
          const P2 dir{std::cos(a3), std::sin(a3)};
          f = link_free(clr, p2[static_cast<std::size_t>(c)], dir, L[2], rad[2], sweep0_3, slope3,
                        min_step_m);
        }
        if (!f) g[static_cast<std::size_t>(c + n12 * i3)] = CellKind::DirichletObstacle;
      }
    }
  }
  cs.seconds = seconds_since(t0);
  return cs;
}

ArmCSpace build_spatial_cspace(const SpatialArm& arm, const Workspace3D& ws, const std::vector<Index>& cells,
                               const CSpaceParams& params) {
  arm.validate();
  const auto t0 = SteadyClock::now();
  ArmCSpace cs;
  cs.axes = make_axes({arm.joints.begin(), arm.joints.end()}, cells);
  cs.grid = Grid(shape_of(cs.axes), CellKind::Free);
  const auto d = cs.half_widths_rad();
  const double L2 = arm.lengths_m[0], L3 = arm.lengths_m[1];
  const double r1 = 0.5 * arm.widths_m[0], r2 = 0.5 * arm.widths_m[1], r3 = 0.5 * arm.widths_m[2];
  const double min_step_m = params.min_step * (ws.is_voxels() ? ws.resolution_m() : 1e-3);
  auto clr = [&ws](const V3& p) { return ws.clearance_m(p); };
  auto& g = cs.grid.cells();
  // The column is invariant under every joint (yaw turns it about its own axis).
  const V3 base = arm.base_m;
  const V3 shoulder{base[0], base[1], base[2] + arm.column_m};
  const bool column_free = arm.column_m > 0
                               ? link_free(clr, base, V3{0, 0, 1}, arm.column_m, r1, 0.0, 0.0, min_step_m)
                               : ws.clearance_m(base) > r1;
  if (!column_free) {
    std::fill(g.begin(), g.end(), CellKind::DirichletObstacle);
    cs.seconds = seconds_since(t0);
    return cs;
  }
  const Index n1 = cs.axes[0].cells, n2 = cs.axes[1].cells, n3 = cs.axes[2].cells;
  const Index n12 = n1 * n2;
  // Yaw and shoulder axes pass through the shoulder: the upper arm's sweep is s (d1 + d2), the
  // forearm's (L2 + s)(d1 + d2) + s d3 (arm/cspace.h).
  const double slope2 = d[0] + d[1], slope3 = d[0] + d[1] + d[2], sweep0_3 = L2 * (d[0] + d[1]);
#pragma omp parallel for schedule(dynamic, 16)
  for (Index c = 0; c < n12; ++c) {
    const Index i1 = c % n1, i2 = c / n1;
    const double q1 = cs.axes[0].angle(static_cast<double>(i1)),
                 q2 = cs.axes[1].angle(static_cast<double>(i2));
    const double c1 = std::cos(q1), s1 = std::sin(q1);
    const V3 dir2{std::cos(q2) * c1, std::cos(q2) * s1, std::sin(q2)};
    const bool f2 = link_free(clr, shoulder, dir2, L2, r2, 0.0, slope2, min_step_m);
    const V3 elbow{shoulder[0] + L2 * dir2[0], shoulder[1] + L2 * dir2[1], shoulder[2] + L2 * dir2[2]};
    for (Index i3 = 0; i3 < n3; ++i3) {
      bool f = f2;
      if (f) {
        const double q23 = q2 + cs.axes[2].angle(static_cast<double>(i3));
        const V3 dir3{std::cos(q23) * c1, std::cos(q23) * s1, std::sin(q23)};
        f = link_free(clr, elbow, dir3, L3, r3, sweep0_3, slope3, min_step_m);
      }
      if (!f) g[static_cast<std::size_t>(c + n12 * i3)] = CellKind::DirichletObstacle;
    }
  }
  cs.seconds = seconds_since(t0);
  return cs;
}

double planar_tip_sweep_m(const ArmCSpace& cs, const PlanarArm& arm) {
  // sweep_n(L_n) = sum_j (L_j + ... + L_n) d_j.
  const auto d = cs.half_widths_rad();
  double s = 0;
  for (int j = 0; j < arm.dof(); ++j) {
    double chain = 0;
    for (int m = j; m < arm.dof(); ++m) chain += arm.lengths_m[static_cast<std::size_t>(m)];
    s += chain * d[static_cast<std::size_t>(j)];
  }
  return s;
}

double spatial_tip_sweep_m(const ArmCSpace& cs, const SpatialArm& arm) {
  const auto d = cs.half_widths_rad();
  const double L2 = arm.lengths_m[0], L3 = arm.lengths_m[1];
  return (L2 + L3) * (d[0] + d[1]) + L3 * d[2];
}

namespace {

// The lattice search of planar_goal_cells / spatial_goal_cells: `in_goal(q)` tests one
// configuration, `tip_sweep_m` bounds the end effector's motion over a cell, `near(q_c, tol)` is
// the candidate filter, `cell_m` the size of the goal region.
template <class InGoal, class Near>
std::vector<GoalConfig> lattice_goals(const ArmCSpace& cs, double tip_sweep_m, double cell_m,
                                      const InGoal& in_goal, const Near& near) {
  const int n = cs.dims();
  // Lattice spacing 2 d_j / k moves the tip by at most 2 tip_sweep / k <= cell_m / 2.
  int k = static_cast<int>(std::ceil(4.0 * tip_sweep_m / cell_m));
  k = std::clamp(k | 1, 1, 9);
  int total = 1;
  for (int i = 0; i < n; ++i) total *= k;
  const auto d = cs.half_widths_rad();
  const Index size = cs.grid.size();
  std::vector<std::vector<double>> found(static_cast<std::size_t>(size));
#pragma omp parallel for schedule(dynamic, 1024)
  for (Index c = 0; c < size; ++c) {
    const auto qc = cs.cell_centre(c);
    if (!near(qc, tip_sweep_m)) continue;
    // Lattice point s: centre first (s = 0 is the middle of every axis for odd k).
    for (int s = 0; s < total; ++s) {
      std::vector<double> q = qc;
      int r = s;
      for (int i = 0; i < n; ++i) {
        const int m = r % k;
        r /= k;
        const int off = (m + 1) / 2 * ((m % 2) ? 1 : -1);  // 0, +1, -1, +2, -2, ...
        q[static_cast<std::size_t>(i)] += 2.0 * d[static_cast<std::size_t>(i)] * off / k;
        if (cs.axes[static_cast<std::size_t>(i)].range.full)
          q[static_cast<std::size_t>(i)] = wrap_angle(q[static_cast<std::size_t>(i)]);
      }
      if (in_goal(q)) {
        found[static_cast<std::size_t>(c)] = std::move(q);
        break;
      }
    }
  }
  std::vector<GoalConfig> out;
  for (Index c = 0; c < size; ++c)
    if (!found[static_cast<std::size_t>(c)].empty())
      out.push_back({c, std::move(found[static_cast<std::size_t>(c)])});
  return out;
}

}  // namespace

std::vector<GoalConfig> planar_goal_cells(const ArmCSpace& cs, const PlanarArm& arm, const Workspace2D& ws,
                                          std::array<double, 2> goal_m) {
  const Index goal_cell = ws.cell_at(goal_m[0], goal_m[1]);
  if (goal_cell < 0)
    throw InputError("--goal-xy " + std::to_string(goal_m[0]) + "," + std::to_string(goal_m[1]) +
                     ": outside the workspace map");
  const Index w = ws.grid().shape().extent(0);
  const double gx = static_cast<double>(goal_cell % w), gy = static_cast<double>(goal_cell / w);
  const double res = ws.resolution_m();
  return lattice_goals(
      cs, planar_tip_sweep_m(cs, arm), res,
      [&](const std::vector<double>& q) {
        const auto e = arm.end_effector(q);
        return ws.cell_at(e[0], e[1]) == goal_cell;
      },
      [&](const std::vector<double>& q, double tol_m) {
        const auto e = arm.end_effector(q);
        const auto p = ws.to_cell(e[0], e[1]);
        const double dx = std::max(std::abs(p[0] - gx) - 0.5, 0.0),
                     dy = std::max(std::abs(p[1] - gy) - 0.5, 0.0);
        return (dx * dx + dy * dy) * res * res <= tol_m * tol_m * (1 + 1e-9);
      });
}

std::vector<GoalConfig> spatial_goal_cells(const ArmCSpace& cs, const SpatialArm& arm, const Workspace3D& ws,
                                           std::array<double, 3> goal_m, double cube_m) {
  V3 lo{}, hi{};
  if (ws.is_voxels()) {
    const Index v = ws.voxel_at(goal_m);
    if (v < 0) throw InputError("--goal-xyz: outside the voxel workspace");
    const Coord c = ws.voxels().shape().coord(v);
    for (int a = 0; a < 3; ++a) {
      lo[a] = ws.origin_m()[a] + ws.resolution_m() * static_cast<double>(c[static_cast<std::size_t>(a)]);
      hi[a] = lo[a] + ws.resolution_m();
    }
    cube_m = ws.resolution_m();
  } else {
    if (!(cube_m > 0)) throw InputError("--goal-size: must be positive (metres)");
    for (int a = 0; a < 3; ++a) {
      lo[a] = goal_m[a] - 0.5 * cube_m;
      hi[a] = goal_m[a] + 0.5 * cube_m;
    }
  }
  auto dist2 = [&](const std::vector<double>& q) {
    const auto e = arm.end_effector({q[0], q[1], q[2]});
    double s = 0;
    for (int a = 0; a < 3; ++a) {
      const double x = std::max({lo[a] - e[a], 0.0, e[a] - hi[a]});
      s += x * x;
    }
    return s;
  };
  return lattice_goals(
      cs, spatial_tip_sweep_m(cs, arm), cube_m, [&](const std::vector<double>& q) { return dist2(q) == 0.0; },
      [&](const std::vector<double>& q, double tol_m) { return dist2(q) <= tol_m * tol_m * (1 + 1e-9); });
}

double segment_box_distance(const V3& a, const V3& b, const V3& lo, const V3& hi) {
  // f(t) = dist(a + t (b - a), box) is convex in t: golden-section search on [0, 1].
  auto f = [&](double t) {
    double s = 0;
    for (int i = 0; i < 3; ++i) {
      const double p = a[i] + t * (b[i] - a[i]);
      const double e = std::max({lo[i] - p, 0.0, p - hi[i]});
      s += e * e;
    }
    return s;
  };
  const double phi = 0.6180339887498949;
  double l = 0, r = 1;
  double x1 = r - phi * (r - l), x2 = l + phi * (r - l);
  double f1 = f(x1), f2 = f(x2);
  for (int it = 0; it < 90 && r - l > 1e-16; ++it) {
    if (f1 <= f2) {
      r = x2;
      x2 = x1;
      f2 = f1;
      x1 = r - phi * (r - l);
      f1 = f(x1);
    } else {
      l = x1;
      x1 = x2;
      f1 = f2;
      x2 = l + phi * (r - l);
      f2 = f(x2);
    }
  }
  return std::sqrt(std::min({f(0.0), f(1.0), f1, f2, f(0.5 * (l + r))}));
}

bool planar_config_collides(const PlanarArm& arm, const Workspace2D& ws, const std::vector<double>& q_rad) {
  const auto p = arm.joint_positions(q_rad);
  const Grid& g = ws.grid();
  const Index w = g.shape().extent(0), h = g.shape().extent(1);
  const double res = ws.resolution_m();
  for (int k = 0; k < arm.dof(); ++k) {
    const double r_cells = 0.5 * arm.widths_m[static_cast<std::size_t>(k)] / res;
    const auto a2 = ws.to_cell(p[static_cast<std::size_t>(k)][0], p[static_cast<std::size_t>(k)][1]);
    const auto b2 = ws.to_cell(p[static_cast<std::size_t>(k) + 1][0], p[static_cast<std::size_t>(k) + 1][1]);
    // Inside the map: the capsule lies in the rectangle iff both ends do, shrunk by r.
    for (const auto& e : {a2, b2})
      if (e[0] - r_cells < -0.5 || e[0] + r_cells > static_cast<double>(w) - 0.5 || e[1] - r_cells < -0.5 ||
          e[1] + r_cells > static_cast<double>(h) - 0.5)
        return true;
    const V3 a{a2[0], a2[1], 0}, b{b2[0], b2[1], 0};
    const Index x0 = std::max<Index>(0, static_cast<Index>(std::floor(std::min(a[0], b[0]) - r_cells)));
    const Index x1 = std::min<Index>(w - 1, static_cast<Index>(std::ceil(std::max(a[0], b[0]) + r_cells)));
    const Index y0 = std::max<Index>(0, static_cast<Index>(std::floor(std::min(a[1], b[1]) - r_cells)));
    const Index y1 = std::min<Index>(h - 1, static_cast<Index>(std::ceil(std::max(a[1], b[1]) + r_cells)));
    for (Index y = y0; y <= y1; ++y)
      for (Index x = x0; x <= x1; ++x) {
        if (g[x + w * y] == CellKind::Free) continue;
        const V3 lo{static_cast<double>(x) - 0.5, static_cast<double>(y) - 0.5, 0};
        const V3 hi{static_cast<double>(x) + 0.5, static_cast<double>(y) + 0.5, 0};
        if (segment_box_distance(a, b, lo, hi) <= r_cells) return true;
      }
  }
  return false;
}

bool spatial_config_collides(const SpatialArm& arm, const Workspace3D& ws,
                             const std::array<double, 3>& q_rad) {
  const auto p = arm.joint_positions(q_rad);
  for (int k = 0; k < 3; ++k) {
    const double r = 0.5 * arm.widths_m[static_cast<std::size_t>(k)];
    const V3& a = p[static_cast<std::size_t>(k)];
    const V3& b = p[static_cast<std::size_t>(k) + 1];
    if (!ws.is_voxels()) {
      for (const auto& box : ws.boxes())
        if (segment_box_distance(a, b, box.min_m, box.max_m) <= r) return true;
      continue;
    }
    const auto& sh = ws.voxels().shape();
    const double res = ws.resolution_m();
    std::array<Index, 3> lo{}, hi{};
    for (int i = 0; i < 3; ++i) {
      // Outside the voxel grid is an obstacle: the capsule must lie inside it.
      const double mn = std::min(a[i], b[i]) - r, mx = std::max(a[i], b[i]) + r;
      if (mn < ws.origin_m()[i] || mx > ws.origin_m()[i] + res * static_cast<double>(sh.extent(i)))
        return true;
      lo[i] = std::max<Index>(0, static_cast<Index>(std::floor((mn - ws.origin_m()[i]) / res)) - 1);
      hi[i] = std::min<Index>(sh.extent(i) - 1,
                              static_cast<Index>(std::floor((mx - ws.origin_m()[i]) / res)) + 1);
    }
    for (Index z = lo[2]; z <= hi[2]; ++z)
      for (Index y = lo[1]; y <= hi[1]; ++y)
        for (Index x = lo[0]; x <= hi[0]; ++x) {
          if (ws.voxels()[x + sh.stride(1) * y + sh.stride(2) * z] == CellKind::Free) continue;
          const V3 vlo{ws.origin_m()[0] + res * static_cast<double>(x),
                       ws.origin_m()[1] + res * static_cast<double>(y),
                       ws.origin_m()[2] + res * static_cast<double>(z)};
          const V3 vhi{vlo[0] + res, vlo[1] + res, vlo[2] + res};
          if (segment_box_distance(a, b, vlo, vhi) <= r) return true;
        }
  }
  return false;
}

}  // namespace hfgrid
