// Pictures of arm plans (arm/render.h): a small RGB canvas with filled rectangles, discs and
// thick line segments (a pixel is painted when its centre lies within half the width of the
// segment: the distance test of a capsule, no anti-aliasing).
#include "hfgrid/arm/render.h"

#include <algorithm>
#include <cmath>

#include "hfgrid/arm/plan.h"
#include "hfgrid/core/error.h"

namespace hfgrid {

namespace {

using Rgb = std::array<std::uint8_t, 3>;

struct Canvas {
  Image img;
  Canvas(Index w, Index h, Rgb bg) {
    img.width = w;
    img.height = h;
    img.channels = 3;
    img.max_value = 255;
    img.samples.resize(static_cast<std::size_t>(w * h * 3));
    for (Index i = 0; i < w * h; ++i)
      for (int c = 0; c < 3; ++c)
        img.samples[static_cast<std::size_t>(i * 3 + c)] = bg[static_cast<std::size_t>(c)];
  }
  void put(Index x, Index y, Rgb c) {
    if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
    for (int k = 0; k < 3; ++k)
      img.samples[static_cast<std::size_t>((y * img.width + x) * 3 + k)] = c[static_cast<std::size_t>(k)];
  }
  void rect(double x0, double y0, double x1, double y1, Rgb c) {
    for (Index y = std::max<Index>(0, static_cast<Index>(std::floor(std::min(y0, y1))));
         y < std::min<Index>(img.height, static_cast<Index>(std::ceil(std::max(y0, y1)))); ++y)
      for (Index x = std::max<Index>(0, static_cast<Index>(std::floor(std::min(x0, x1))));
           x < std::min<Index>(img.width, static_cast<Index>(std::ceil(std::max(x0, x1)))); ++x)
        put(x, y, c);
  }
  void line(double x0, double y0, double x1, double y1, double width, Rgb c) {
    const double r = std::max(0.5, 0.5 * width);
    const double dx = x1 - x0, dy = y1 - y0, l2 = dx * dx + dy * dy;
    const Index xa = static_cast<Index>(std::floor(std::min(x0, x1) - r)),
                xb = static_cast<Index>(std::ceil(std::max(x0, x1) + r));
    const Index ya = static_cast<Index>(std::floor(std::min(y0, y1) - r)),
                yb = static_cast<Index>(std::ceil(std::max(y0, y1) + r));
    for (Index y = std::max<Index>(0, ya); y <= std::min(yb, img.height - 1); ++y)
      for (Index x = std::max<Index>(0, xa); x <= std::min(xb, img.width - 1); ++x) {
        const double px = static_cast<double>(x) + 0.5 - x0, py = static_cast<double>(y) + 0.5 - y0;
        const double t = l2 > 0 ? std::clamp((px * dx + py * dy) / l2, 0.0, 1.0) : 0.0;
        const double ex = px - t * dx, ey = py - t * dy;
        if (ex * ex + ey * ey <= r * r) put(x, y, c);
      }
  }
  void disc(double x, double y, double r, Rgb c) { line(x, y, x, y, 2 * r, c); }
};

Rgb mix(Rgb a, Rgb b, double t) {
  Rgb o{};
  for (int i = 0; i < 3; ++i)
    o[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(
        std::lround((1 - t) * a[static_cast<std::size_t>(i)] + t * b[static_cast<std::size_t>(i)]));
  return o;
}

constexpr Rgb kPath{230, 0, 200}, kStart{0, 170, 0}, kEnd{20, 60, 230}, kGoal{230, 20, 30};
constexpr Rgb kArmFirst{150, 200, 255}, kArmLast{0, 40, 140}, kTrace{255, 140, 0};

// Frames of the path: `frames` configurations evenly spaced in joint-space arc length.
JointPath frames_of(const JointPath& path, const std::vector<bool>& periodic, int frames) {
  const auto dense = densify_joint_path(path, periodic, 0.01);
  JointPath out;
  if (dense.empty()) return out;
  const int n = std::max(1, frames);
  for (int f = 0; f < n; ++f) {
    const std::size_t i =
        n == 1 ? dense.size() - 1
               : (dense.size() - 1) * static_cast<std::size_t>(f) / static_cast<std::size_t>(n - 1);
    out.push_back(dense[i]);
  }
  return out;
}

std::vector<bool> periodic_of(const ArmCSpace& cs) {
  std::vector<bool> p;
  for (const auto& a : cs.axes) p.push_back(a.range.full);
  return p;
}

}  // namespace

Image render_arm_cspace(const ArmCSpace& cs, const Grid& g, const JointPath& path, int scale,
                        const std::vector<Index>& dropped_goals) {
  if (cs.dims() < 2) throw InputError("render_arm_cspace: needs 2 or 3 joints");
  const Index n1 = cs.axes[0].cells, n2 = cs.axes[1].cells;
  const Index n3 = cs.dims() > 2 ? cs.axes[2].cells : 1;
  const double s = scale;
  Canvas cv(n1 * scale, n2 * scale, {255, 255, 255});
  std::vector<char> drop(static_cast<std::size_t>(g.size()), 0);
  for (Index c : dropped_goals) drop[static_cast<std::size_t>(c)] = 1;
  for (Index i2 = 0; i2 < n2; ++i2)
    for (Index i1 = 0; i1 < n1; ++i1) {
      Index blocked = 0;
      bool goal = false, dropped = false;
      for (Index i3 = 0; i3 < n3; ++i3) {
        const CellKind k = g[i1 + n1 * (i2 + n2 * i3)];
        blocked += is_blocked(k);
        goal = goal || k == CellKind::Goal;
        dropped = dropped || drop[static_cast<std::size_t>(i1 + n1 * (i2 + n2 * i3))];
      }
      const double frac = static_cast<double>(blocked) / static_cast<double>(n3);
      Rgb c = mix({255, 255, 255}, {0, 0, 0}, n3 == 1 ? frac : 0.15 + 0.85 * frac);
      if (n3 > 1 && blocked == 0) c = {255, 255, 255};
      if (dropped) c = {120, 0, 10};
      if (goal) c = kGoal;
      const double y = static_cast<double>(n2 - 1 - i2);  // joint 2 upwards
      cv.rect(static_cast<double>(i1) * s, y * s, static_cast<double>(i1 + 1) * s, (y + 1) * s, c);
    }
  // Few goal cells (point goals of a 2-link arm) are circled so they show at any scale.
  {
    std::vector<std::array<Index, 2>> marks;
    for (Index c = 0; c < g.size() && marks.size() <= 64; ++c)
      if (g[c] == CellKind::Goal || drop[static_cast<std::size_t>(c)])
        marks.push_back({c % n1, (c / n1) % n2});
    if (marks.size() <= 64)
      for (const auto& m : marks) {
        const double cx = (static_cast<double>(m[0]) + 0.5) * s,
                     cy = (static_cast<double>(n2 - 1 - m[1]) + 0.5) * s;
        const double r = std::max(6.0, 3.0 * s);
        for (int a = 0; a < 48; ++a) {
          const double t0 = 2 * kPi * a / 48, t1 = 2 * kPi * (a + 1) / 48;
          cv.line(cx + r * std::cos(t0), cy + r * std::sin(t0), cx + r * std::cos(t1), cy + r * std::sin(t1),
                  2.0, kGoal);
        }
      }
  }
  auto px = [&](const std::vector<double>& q) {
    const double x = cs.axes[0].coordinate(q[0]), y = cs.axes[1].coordinate(q[1]);
    return std::array<double, 2>{(x + 0.5) * s, (static_cast<double>(n2) - 0.5 - y) * s};
  };
  const auto dense =
      densify_joint_path(path, periodic_of(cs), std::min(cs.axes[0].step_rad(), cs.axes[1].step_rad()) * 0.5);
  const double w = std::max(1.5, 0.6 * s);
  for (std::size_t i = 1; i < dense.size(); ++i) {
    const auto a = px(dense[i - 1]), b = px(dense[i]);
    // A wrap through +-pi: the segment leaves one side and enters the other; not drawn across.
    if (std::abs(a[0] - b[0]) > 0.5 * cv.img.width || std::abs(a[1] - b[1]) > 0.5 * cv.img.height) continue;
    cv.line(a[0], a[1], b[0], b[1], w, kPath);
  }
  if (!path.empty()) {
    const auto a = px(path.front()), b = px(path.back());
    cv.disc(a[0], a[1], std::max(3.0, 1.5 * s), kStart);
    cv.disc(b[0], b[1], std::max(3.0, 1.5 * s), kEnd);
  }
  return cv.img;
}

Image render_planar_workspace(const Workspace2D& ws, const PlanarArm& arm, const JointPath& path, int frames,
                              int scale, std::optional<std::array<double, 2>> goal_m) {
  const Grid& g = ws.grid();
  const Index w = g.shape().extent(0), h = g.shape().extent(1);
  const double s = scale;
  Canvas cv(w * scale, h * scale, {255, 255, 255});
  for (Index y = 0; y < h; ++y)
    for (Index x = 0; x < w; ++x)
      if (g[x + w * y] != CellKind::Free)
        cv.rect(static_cast<double>(x) * s, static_cast<double>(y) * s, static_cast<double>(x + 1) * s,
                static_cast<double>(y + 1) * s, {0, 0, 0});
  auto px = [&](const std::array<double, 2>& p) {
    const auto c = ws.to_cell(p[0], p[1]);
    return std::array<double, 2>{(c[0] + 0.5) * s, (c[1] + 0.5) * s};
  };
  std::vector<bool> periodic;
  for (const auto& j : arm.joints) periodic.push_back(j.full);
  const auto fr = frames_of(path, periodic, frames);
  for (std::size_t f = 0; f < fr.size(); ++f) {
    const Rgb c = mix(kArmFirst, kArmLast,
                      fr.size() > 1 ? static_cast<double>(f) / static_cast<double>(fr.size() - 1) : 1.0);
    const auto p = arm.joint_positions(fr[f]);
    for (std::size_t k = 0; k + 1 < p.size(); ++k) {
      const auto a = px(p[k]), b = px(p[k + 1]);
      cv.line(a[0], a[1], b[0], b[1], std::max(2.0, arm.widths_m[k] / ws.resolution_m() * s), c);
    }
    for (const auto& j : p) {
      const auto a = px(j);
      cv.disc(a[0], a[1], std::max(1.5, 0.6 * s), {90, 90, 90});
    }
  }
  const auto dense = densify_joint_path(path, periodic, 0.005);
  for (std::size_t i = 1; i < dense.size(); ++i) {
    const auto a = px(arm.end_effector(dense[i - 1])), b = px(arm.end_effector(dense[i]));
    cv.line(a[0], a[1], b[0], b[1], std::max(1.5, 0.4 * s), kTrace);
  }
  const auto b = px(arm.base_m);
  cv.disc(b[0], b[1], std::max(3.0, 1.2 * s), kStart);
  if (goal_m) {
    const auto gp = px(*goal_m);
    cv.disc(gp[0], gp[1], std::max(3.0, 1.2 * s), kGoal);
  }
  return cv.img;
}

Image render_spatial_workspace(const Workspace3D& ws, const SpatialArm& arm, const JointPath& path,
                               int frames, int panel_px, std::optional<std::array<double, 3>> goal_m) {
  // The view: the arm's reach around its base (obstacles beyond it are clipped).
  const double reach = arm.lengths_m[0] + arm.lengths_m[1];
  std::array<double, 3> lo{arm.base_m[0] - reach, arm.base_m[1] - reach, arm.base_m[2] - 0.1 * reach};
  std::array<double, 3> hi{arm.base_m[0] + reach, arm.base_m[1] + reach,
                           arm.base_m[2] + arm.column_m + reach};
  const double span = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]}) * 1.05;
  const double px_per_m = static_cast<double>(panel_px) / span;
  const Index margin = 8;
  Canvas cv(2 * panel_px + 3 * margin, panel_px + 2 * margin, {255, 255, 255});
  // Panel 0: top view (x, y); panel 1: side view (x, z).
  auto to_px = [&](int panel, const std::array<double, 3>& p) {
    const int va = panel == 0 ? 1 : 2;
    const double ox = static_cast<double>(margin + panel * (panel_px + margin));
    return std::array<double, 2>{
        ox + (p[0] - lo[0]) * px_per_m + 0.025 * panel_px,
        static_cast<double>(margin + panel_px) -
            (p[static_cast<std::size_t>(va)] - lo[static_cast<std::size_t>(va)]) * px_per_m -
            0.025 * panel_px};
  };
  for (int panel = 0; panel < 2; ++panel) {
    const auto a = to_px(panel, lo);
    cv.rect(a[0] - 0.025 * panel_px, a[1] - panel_px + 0.025 * panel_px, a[0] - 0.025 * panel_px + panel_px,
            a[1] + 0.025 * panel_px, {250, 250, 250});
    // Clipped to the panel; in the top view the shade darkens with the box's top height, and
    // higher boxes are drawn over lower ones.
    auto draw_box = [&](std::array<double, 3> bmin, std::array<double, 3> bmax, Rgb) {
      for (int k = 0; k < 3; ++k) {
        bmin[k] = std::clamp(bmin[k], lo[k], lo[k] + span / 1.05);
        bmax[k] = std::clamp(bmax[k], lo[k], lo[k] + span / 1.05);
      }
      const double t = std::clamp((bmax[2] - lo[2]) / (hi[2] - lo[2]), 0.0, 1.0);
      const Rgb c = panel == 0 ? mix({215, 215, 205}, {70, 70, 70}, t) : Rgb{110, 110, 110};
      const auto p0 = to_px(panel, bmin), p1 = to_px(panel, bmax);
      cv.rect(p0[0], p0[1], p1[0], p1[1], c);
    };
    if (ws.is_voxels()) {
      const auto& sh = ws.voxels().shape();
      for (Index i = 0; i < ws.voxels().size(); ++i) {
        if (ws.voxels()[i] == CellKind::Free) continue;
        const Coord c = sh.coord(i);
        std::array<double, 3> bmin{}, bmax{};
        for (int k = 0; k < 3; ++k) {
          bmin[k] =
              ws.origin_m()[k] + ws.resolution_m() * static_cast<double>(c[static_cast<std::size_t>(k)]);
          bmax[k] = bmin[k] + ws.resolution_m();
        }
        draw_box(bmin, bmax, {110, 110, 110});
      }
    } else {
      std::vector<Box3> boxes = ws.boxes();
      std::sort(boxes.begin(), boxes.end(),
                [](const Box3& x, const Box3& y) { return x.max_m[2] < y.max_m[2]; });
      for (const auto& b : boxes) draw_box(b.min_m, b.max_m, {110, 110, 110});
    }
  }
  std::vector<bool> periodic;
  for (const auto& j : arm.joints) periodic.push_back(j.full);
  const auto fr = frames_of(path, periodic, frames);
  const double lw = std::max(2.0, 0.02 * panel_px);
  for (int panel = 0; panel < 2; ++panel) {
    for (std::size_t f = 0; f < fr.size(); ++f) {
      const Rgb c = mix(kArmFirst, kArmLast,
                        fr.size() > 1 ? static_cast<double>(f) / static_cast<double>(fr.size() - 1) : 1.0);
      const auto p = arm.joint_positions({fr[f][0], fr[f][1], fr[f][2]});
      for (std::size_t k = 0; k + 1 < p.size(); ++k) {
        const auto a = to_px(panel, p[k]), b = to_px(panel, p[k + 1]);
        cv.line(a[0], a[1], b[0], b[1], std::max(lw, arm.widths_m[k] * px_per_m), c);
      }
    }
    const auto dense = densify_joint_path(path, periodic, 0.005);
    for (std::size_t i = 1; i < dense.size(); ++i) {
      const auto a = to_px(panel, arm.end_effector({dense[i - 1][0], dense[i - 1][1], dense[i - 1][2]}));
      const auto b = to_px(panel, arm.end_effector({dense[i][0], dense[i][1], dense[i][2]}));
      cv.line(a[0], a[1], b[0], b[1], 0.5 * lw, kTrace);
    }
    const auto b = to_px(panel, arm.base_m);
    cv.disc(b[0], b[1], lw, kStart);
    if (goal_m) {
      const auto gp = to_px(panel, *goal_m);
      cv.disc(gp[0], gp[1], lw, kGoal);
    }
  }
  return cv.img;
}

Image render_joint_plot(const ArmCSpace& cs, const JointPath& path, int width_px, int height_px) {
  const Index margin = 10;
  Canvas cv(width_px, height_px, {255, 255, 255});
  const double w = width_px - 2 * margin, h = height_px - 2 * margin;
  for (int k = -2; k <= 2; ++k) {
    const double y = static_cast<double>(margin) + h * (0.5 - k * 0.25);
    cv.line(static_cast<double>(margin), y, static_cast<double>(margin) + w, y, k == 0 ? 2.0 : 1.0,
            k == 0 ? Rgb{150, 150, 150} : Rgb{210, 210, 210});
  }
  const auto periodic = periodic_of(cs);
  const auto dense = densify_joint_path(path, periodic, 0.005);
  if (dense.size() < 2) return cv.img;
  std::vector<double> t(dense.size(), 0.0);
  for (std::size_t i = 1; i < dense.size(); ++i) {
    double s = 0;
    for (std::size_t j = 0; j < dense[i].size(); ++j) {
      double d = dense[i][j] - dense[i - 1][j];
      if (periodic[j]) d = wrap_angle(d);
      s += d * d;
    }
    t[i] = t[i - 1] + std::sqrt(s);
  }
  const double T = t.back() > 0 ? t.back() : 1.0;
  const Rgb colours[3] = {{220, 30, 30}, {20, 160, 40}, {30, 60, 220}};
  for (std::size_t j = 0; j < dense[0].size() && j < 3; ++j)
    for (std::size_t i = 1; i < dense.size(); ++i) {
      const double a = dense[i - 1][j], b = dense[i][j];
      if (std::abs(a - b) > kPi) continue;  // a wrap through +-pi
      const double x0 = static_cast<double>(margin) + w * t[i - 1] / T,
                   x1 = static_cast<double>(margin) + w * t[i] / T;
      const double y0 = static_cast<double>(margin) + h * (0.5 - a / (2 * kPi));
      const double y1 = static_cast<double>(margin) + h * (0.5 - b / (2 * kPi));
      cv.line(x0, y0, x1, y1, 2.5, colours[j]);
    }
  return cv.img;
}

}  // namespace hfgrid
