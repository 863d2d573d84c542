// Workcells and independent checks shared by the arm tests.
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include "hfgrid/arm/cspace.h"
#include "hfgrid/core/map_io.h"

namespace hfgrid::test {

struct Rect {
  double x0, y0, x1, y1;  // metres
};

/// A W x H map of `res_m` cells whose lower-left corner is at `origin`; a cell is occupied when
/// its square overlaps one of `rects` (with positive area).
inline Workspace2D make_workcell(Index w, Index h, double res_m, std::array<double, 2> origin,
                                 const std::vector<Rect>& rects) {
  Grid g(GridShape({w, h}));
  MapMetadata meta;
  meta.metric = true;
  meta.resolution_m = res_m;
  meta.origin = {origin[0], origin[1], 0};
  for (Index y = 0; y < h; ++y)
    for (Index x = 0; x < w; ++x) {
      // Row y = 0 is the top row: its lower edge lies at origin_y + (h - 1 - y) res.
      const double cx0 = origin[0] + static_cast<double>(x) * res_m,
                   cy0 = origin[1] + static_cast<double>(h - 1 - y) * res_m;
      for (const auto& r : rects)
        if (cx0 < r.x1 - 1e-9 && cx0 + res_m > r.x0 + 1e-9 && cy0 < r.y1 - 1e-9 && cy0 + res_m > r.y0 + 1e-9)
          g[x + w * y] = CellKind::DirichletObstacle;
    }
  return Workspace2D(std::move(g), meta);
}

/// The smallest angular distance between two angles (radians).
inline double angle_dist(double a, double b) { return std::abs(wrap_angle(a - b)); }

}  // namespace hfgrid::test
