#include "hfgrid/planner/streamline.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace hfgrid {

namespace {

// The cell whose closed box [c - 0.5, c + 0.5] holds p, wrapped; -1 outside the grid.
Index cell_of_point(const GridShape& shape, std::span<const double> p) {
  Index idx = 0;
  for (int a = 0; a < shape.dims(); ++a) {
    Index c = static_cast<Index>(std::floor(p[static_cast<std::size_t>(a)] + 0.5));
    const Index e = shape.extent(a);
    if (shape.periodic(a)) {
      c %= e;
      if (c < 0) c += e;
    } else if (c < 0 || c >= e) {
      return -1;
    }
    idx += c * shape.stride(a);
  }
  return idx;
}

void wrap_point(const GridShape& shape, std::span<double> p) {
  for (int a = 0; a < shape.dims(); ++a) {
    if (!shape.periodic(a)) continue;
    const double e = static_cast<double>(shape.extent(a));
    double& x = p[static_cast<std::size_t>(a)];
    x = std::fmod(x + 0.5, e);
    if (x < 0) x += e;
    x -= 0.5;
    if (x >= e - 0.5) x -= e;
  }
}

double norm(std::span<const double> v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return std::sqrt(s);
}

}  // namespace

void wrapped_delta(const GridShape& shape, std::span<const double> a, std::span<const double> b,
                   std::span<double> d) {
  for (int i = 0; i < shape.dims(); ++i) {
    double x = b[static_cast<std::size_t>(i)] - a[static_cast<std::size_t>(i)];
    if (shape.periodic(i)) {
      const double e = static_cast<double>(shape.extent(i));
      x -= e * std::round(x / e);
    }
    d[static_cast<std::size_t>(i)] = x;
  }
}

SegmentCheck check_segment(const Grid& grid, std::span<const double> p0, std::span<const double> p1) {
  // Blocked cells count as their box grown by kTouch: a segment that grazes a blocked cell, or
  // slips through the single point where two blocked cells meet diagonally (which the 2n
  // neighbourhood does not connect), counts as entering it.
  constexpr double kTouch = 1e-9;
  const auto& shape = grid.shape();
  const int n = shape.dims();
  std::array<double, kMaxDims> d{};
  std::array<Index, kMaxDims> lo{}, hi{}, c{};
  for (int a = 0; a < n; ++a) {
    const auto ua = static_cast<std::size_t>(a);
    d[ua] = p1[ua] - p0[ua];
    const double mn = std::min(p0[ua], p1[ua]), mx = std::max(p0[ua], p1[ua]);
    // cells whose grown interval (c - 0.5 - kTouch, c + 0.5 + kTouch) meets [mn, mx]
    lo[ua] = static_cast<Index>(std::floor(mn - 0.5 - kTouch)) + 1;
    hi[ua] = static_cast<Index>(std::ceil(mx + 0.5 + kTouch)) - 1;
    if (hi[ua] < lo[ua]) hi[ua] = lo[ua];
    c[ua] = lo[ua];
  }
  SegmentCheck res;
  double first_blocked = 2.0, goal_lo = 2.0, goal_hi = 2.0;
  while (true) {
    Index idx = 0;
    bool outside = false;
    for (int a = 0; a < n; ++a) {
      Index x = c[static_cast<std::size_t>(a)];
      const Index e = shape.extent(a);
      if (shape.periodic(a)) {
        x %= e;
        if (x < 0) x += e;
      } else if (x < 0 || x >= e) {
        outside = true;
      }
      idx += x * shape.stride(a);
    }
    const bool blocked = outside || is_blocked(grid[idx]);
    const double grow = blocked ? kTouch : 0.0;
    // the open parameter interval in which the segment is strictly inside (grown) cell c
    double tl = 0.0, th = 1.0;
    bool empty = false;
    for (int a = 0; a < n && !empty; ++a) {
      const auto ua = static_cast<std::size_t>(a);
      const double b0 = static_cast<double>(c[ua]) - 0.5 - grow, b1 = static_cast<double>(c[ua]) + 0.5 + grow;
      if (d[ua] == 0.0) {
        empty = !(p0[ua] > b0 && p0[ua] < b1);
      } else {
        double t0 = (b0 - p0[ua]) / d[ua], t1 = (b1 - p0[ua]) / d[ua];
        if (t0 > t1) std::swap(t0, t1);
        tl = std::max(tl, t0);
        th = std::min(th, t1);
        empty = !(tl < th);
      }
    }
    if (!empty) {
      if (blocked) {
        first_blocked = std::min(first_blocked, tl);
      } else if (grid[idx] == CellKind::Goal && tl < goal_lo) {
        goal_lo = tl;
        goal_hi = th;
      }
    }
    int a = 0;
    for (; a < n; ++a) {
      const auto ua = static_cast<std::size_t>(a);
      if (++c[ua] <= hi[ua]) break;
      c[ua] = lo[ua];
    }
    if (a == n) break;
  }
  if (goal_lo < 2.0 && goal_lo < first_blocked) {
    res.goal = true;
    res.goal_t = 0.5 * (goal_lo + std::min(goal_hi, first_blocked));
    return res;
  }
  res.blocked = first_blocked < 2.0;
  return res;
}

StreamlineTracer::StreamlineTracer(const PlanningField& field, StreamlineParams params)
    : field_(field), params_(params) {}

bool StreamlineTracer::escape(std::vector<double>& p, Streamline& out) const {
  const Grid& grid = field_.grid();
  const auto& shape = grid.shape();
  const int n = shape.dims();
  const Index c0 = cell_of_point(shape, p);
  if (c0 < 0 || is_blocked(grid[c0])) return false;
  const PotentialKey ref = field_.interpolate(p);
  const Index limit = params_.escape_search_cells > 0 ? params_.escape_search_cells : grid.size();
  // breadth-first search, layer by layer, for the nearest cells strictly above ref in u
  std::unordered_map<Index, Index> parent;
  parent.reserve(64);
  parent.emplace(c0, -1);
  std::vector<Index> layer{c0}, next;
  Index best = -1;
  PotentialKey best_key;
  if (field_.above(field_.key(c0), ref) && grid[c0] != CellKind::Goal) {
    // the cell's own centre lies above the point: go there first
    best = c0;
    best_key = field_.key(c0);
  }
  while (best < 0 && !layer.empty() && static_cast<Index>(parent.size()) < limit) {
    next.clear();
    for (const Index cur : layer)
      for (int a = 0; a < n; ++a)
        for (int dir = -1; dir <= 1; dir += 2) {
          const Index nb = shape.neighbor(cur, a, dir);
          if (nb < 0 || is_blocked(grid[nb]) || parent.count(nb)) continue;
          parent.emplace(nb, cur);
          next.push_back(nb);
          const PotentialKey k = field_.key(nb);
          if (field_.above(k, ref) && (best < 0 || field_.above(k, best_key) ||
                                       (grid[nb] == CellKind::Goal && grid[best] != CellKind::Goal))) {
            best = nb;
            best_key = k;
          }
        }
    layer.swap(next);
  }
  if (best < 0) return false;
  // the route: p -> centre of c0 -> ... -> centre of best, through face-adjacent open cells
  std::vector<Index> route;
  for (Index c = best; c >= 0; c = parent.at(c)) route.push_back(c);
  std::reverse(route.begin(), route.end());
  std::vector<double> q(static_cast<std::size_t>(n)), dlt(static_cast<std::size_t>(n));
  for (const Index c : route) {
    const Coord cc = shape.coord(c);
    for (int a = 0; a < n; ++a)
      q[static_cast<std::size_t>(a)] = static_cast<double>(cc[static_cast<std::size_t>(a)]);
    wrapped_delta(shape, p, q, dlt);
    const double len = norm(dlt);
    if (len == 0.0) continue;
    out.length_cells += len;
    out.points.insert(out.points.end(), q.begin(), q.end());
    p = q;
  }
  ++out.escapes;
  return true;
}

Streamline StreamlineTracer::trace(std::span<const double> start,
                                   const std::function<bool(std::span<const double>)>& stop) const {
  const Grid& grid = field_.grid();
  const auto& shape = grid.shape();
  const int n = shape.dims();
  const auto un = static_cast<std::size_t>(n);
  Streamline out;
  out.dims = n;
  std::vector<double> p(start.begin(), start.end());
  wrap_point(shape, p);
  out.points.insert(out.points.end(), p.begin(), p.end());
  const Index max_steps = params_.max_steps > 0 ? params_.max_steps : 50 * grid.size() + 100000;
  const Index max_escapes = params_.max_escapes > 0 ? params_.max_escapes : grid.size();
  std::vector<double> k1(un), k2(un), k3(un), k4(un), q(un), pn(un), err(un), alt(un);
  std::vector<char> fixed(un, 0);
  double h = params_.h_init_cells;
  PotentialKey cur_key = field_.interpolate(p);
  auto finish = [&](bool reached, std::string reason) {
    out.reached = reached;
    out.reason = std::move(reason);
    return out;
  };
  auto append = [&](const std::vector<double>& x, double len) {
    out.length_cells += len;
    out.points.insert(out.points.end(), x.begin(), x.end());
  };
  auto normalise = [&](std::vector<double>& d) {
    double s = 0.0;
    for (std::size_t a = 0; a < un; ++a) {
      if (fixed[a]) d[a] = 0.0;
      s += d[a] * d[a];
    }
    if (!(s > 1e-24)) return false;
    s = 1.0 / std::sqrt(s);
    for (double& x : d) x *= s;
    return true;
  };
  // The direction at p. The multilinear interpolant is smooth inside each piece between cell
  // centres and only continuous across the faces (integer coordinates); on a face whose two
  // pieces both point into it, the streamline slides along the face (Filippov's convention for
  // a discontinuous right-hand side): that axis is fixed for the step.
  auto start_direction = [&]() {
    std::fill(fixed.begin(), fixed.end(), 0);
    if (field_.direction(p, k1) != DirectionStatus::Ok) return false;
    for (std::size_t a = 0; a < un; ++a) {
      if (!(k1[a] < 0.0) || p[a] != std::floor(p[a])) continue;
      // on a face and heading into the lower piece: ask that piece
      std::copy(p.begin(), p.end(), q.begin());
      q[a] = p[a] - 1e-9;
      if (field_.direction(q, alt) == DirectionStatus::Ok && alt[a] < 0.0) {
        k1 = alt;
      } else {
        fixed[a] = 1;
      }
    }
    return normalise(k1);
  };
  auto eval_at = [&](double s, const std::vector<double>& dir, std::vector<double>& res) {
    for (std::size_t a = 0; a < un; ++a) q[a] = p[a] + s * dir[a];
    const Index c = cell_of_point(shape, q);
    if (c < 0 || is_blocked(grid[c])) return false;
    if (grid[c] == CellKind::Goal) {
      res = dir;
      return true;
    }
    return field_.direction(q, res) == DirectionStatus::Ok && normalise(res);
  };
  while (true) {
    const Index cell = cell_of_point(shape, p);
    if (cell >= 0 && grid[cell] == CellKind::Goal) return finish(true, "reached the goal");
    if (stop && stop(p)) return finish(true, "reached the goal (joined a traced streamline)");
    if (out.steps >= max_steps)
      return finish(false, "step budget exhausted after " + std::to_string(out.steps) + " steps");
    ++out.steps;
    if (!start_direction()) {
      if (out.escapes >= max_escapes) return finish(false, "escape budget exhausted");
      if (!escape(p, out)) return finish(false, "no point of lower potential within the escape search");
      cur_key = field_.interpolate(p);
      h = params_.h_init_cells;
      continue;
    }
    // distance along k1 to the boundary of the current piece
    double h_face = std::numeric_limits<double>::infinity();
    int face_axis = -1;
    double face_at = 0.0;
    for (std::size_t a = 0; a < un; ++a) {
      if (fixed[a] || k1[a] == 0.0) continue;
      const double fl = std::floor(p[a]);
      double dist = 0.0, target = 0.0;
      if (k1[a] > 0.0) {
        dist = fl + 1.0 - p[a];
        target = fl + 1.0;
      } else {
        dist = p[a] - fl;
        target = fl;
        if (dist == 0.0) {
          dist = 1.0;
          target = fl - 1.0;
        }
      }
      const double t = dist / std::abs(k1[a]);
      if (t < h_face) {
        h_face = t;
        face_axis = static_cast<int>(a);
        face_at = target;
      }
    }
    bool accepted = false;
    while (!accepted && h >= params_.h_min_cells) {
      const bool to_face = h_face <= h;
      const double ht = to_face ? h_face : h;
      // Bogacki-Shampine 3(2): nodes (0, 1/2, 3/4, 1)
      bool ok = eval_at(0.5 * ht, k1, k2) && eval_at(0.75 * ht, k2, k3);
      double e = 0.0;
      if (ok) {
        for (std::size_t a = 0; a < un; ++a)
          pn[a] = p[a] + ht * (2.0 / 9 * k1[a] + 1.0 / 3 * k2[a] + 4.0 / 9 * k3[a]);
        if (to_face) pn[static_cast<std::size_t>(face_axis)] = face_at;  // land exactly on the face
        std::vector<double> dir(un);
        for (std::size_t a = 0; a < un; ++a) dir[a] = (pn[a] - p[a]) / std::max(ht, 1e-300);
        ok = eval_at(ht, dir, k4);
        if (ok) {
          for (std::size_t a = 0; a < un; ++a)
            err[a] = ht * (-5.0 / 72 * k1[a] + 1.0 / 12 * k2[a] + 1.0 / 9 * k3[a] - 1.0 / 8 * k4[a]);
          e = norm(err);
        }
      }
      if (ok && e <= params_.tol_cells) {
        const SegmentCheck sc = check_segment(grid, p, pn);
        if (sc.goal) {
          double len = 0.0;
          for (std::size_t a = 0; a < un; ++a) {
            pn[a] = p[a] + sc.goal_t * (pn[a] - p[a]);
            len += (pn[a] - p[a]) * (pn[a] - p[a]);
          }
          append(pn, std::sqrt(len));
          return finish(true, "reached the goal");
        }
        if (!sc.blocked) {
          const PotentialKey nk = field_.interpolate(pn);
          if (field_.step_ok(cur_key, nk)) {
            double len = 0.0;
            for (std::size_t a = 0; a < un; ++a) len += (pn[a] - p[a]) * (pn[a] - p[a]);
            wrap_point(shape, pn);
            append(pn, std::sqrt(len));
            p = pn;
            cur_key = nk;
            accepted = true;
            const double grow = e > 0.0 ? std::clamp(0.9 * std::cbrt(params_.tol_cells / e), 0.2, 5.0) : 5.0;
            h = to_face ? std::max(h, std::min(params_.h_max_cells, ht * grow))
                        : std::min(params_.h_max_cells, ht * grow);
            break;
          }
        }
        h = 0.5 * ht;  // blocked, or climbing in phi at a kink: shorten
      } else if (ok) {
        h = ht * std::clamp(0.9 * std::cbrt(params_.tol_cells / e), 0.2, 0.9);
      } else {
        h = 0.5 * ht;
      }
    }
    if (accepted) continue;
    // At a wall: slide along it, the direction's components into the wall removed (the largest
    // remaining projection first), with a short straight step.
    h = params_.h_init_cells;
    bool slid = false;
    const int subsets = 1 << n;
    std::vector<double> best(un);
    for (double len : {0.25, 0.05, 0.01}) {
      double best_dot = 0.0;
      for (int m = 1; m < subsets; ++m) {  // m: the axes kept
        double nn = 0.0;
        for (int a = 0; a < n; ++a)
          nn += ((m >> a) & 1) ? k1[static_cast<std::size_t>(a)] * k1[static_cast<std::size_t>(a)] : 0.0;
        if (!(nn > 1e-12) || nn <= best_dot) continue;
        const double inv = 1.0 / std::sqrt(nn);
        for (int a = 0; a < n; ++a)
          pn[static_cast<std::size_t>(a)] =
              p[static_cast<std::size_t>(a)] +
              (((m >> a) & 1) ? len * k1[static_cast<std::size_t>(a)] * inv : 0.0);
        const SegmentCheck sc = check_segment(grid, p, pn);
        if (sc.blocked || (!sc.goal && !field_.step_ok(cur_key, field_.interpolate(pn)))) continue;
        best_dot = nn;
        best = pn;
      }
      if (best_dot > 0.0) {
        const SegmentCheck sc = check_segment(grid, p, best);
        if (sc.goal) {
          for (std::size_t a = 0; a < un; ++a) best[a] = p[a] + sc.goal_t * (best[a] - p[a]);
          append(best, sc.goal_t * len);
          return finish(true, "reached the goal");
        }
        wrap_point(shape, best);
        append(best, len);
        p = best;
        cur_key = field_.interpolate(p);
        slid = true;
        break;
      }
    }
    if (slid) continue;
    if (out.escapes >= max_escapes) return finish(false, "escape budget exhausted");
    if (!escape(p, out)) return finish(false, "no point of lower potential within the escape search");
    cur_key = field_.interpolate(p);
  }
}

std::vector<double> turning_angles(const Streamline& path, const GridShape& shape, double min_seg_cells) {
  std::vector<double> out;
  const int n = path.dims;
  std::vector<double> prev(static_cast<std::size_t>(n)), cur(static_cast<std::size_t>(n));
  bool have_prev = false;
  Index last = 0;
  for (Index i = 1; i < path.size(); ++i) {
    wrapped_delta(shape, path.point(last), path.point(i), cur);
    const double len = norm(cur);
    if (len < min_seg_cells) continue;
    if (have_prev) {
      double dot = 0.0;
      for (int a = 0; a < n; ++a) dot += prev[static_cast<std::size_t>(a)] * cur[static_cast<std::size_t>(a)];
      dot /= norm(prev) * len;
      out.push_back(std::acos(std::clamp(dot, -1.0, 1.0)));
    }
    prev = cur;
    have_prev = true;
    last = i;
  }
  return out;
}

}  // namespace hfgrid
