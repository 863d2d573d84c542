// The independent crossing check of planned paths (path_check.h).
#include "hfgrid/planner/path_check.h"

#include <algorithm>
#include <cmath>

#include "hfgrid/core/error.h"

namespace hfgrid {

namespace {

// Does the segment a-b meet the open unit square centred at c? Separating axes: the two box
// axes and the segment's normal (Ericson 2005, §5.3.3).
bool segment_meets_open_square(double ax, double ay, double bx, double by, double cx, double cy) {
  const double mx = 0.5 * (ax + bx) - cx, my = 0.5 * (ay + by) - cy;
  const double hx = 0.5 * (bx - ax), hy = 0.5 * (by - ay);
  if (std::abs(mx) >= 0.5 + std::abs(hx) || std::abs(my) >= 0.5 + std::abs(hy)) return false;
  return std::abs(mx * hy - my * hx) < 0.5 * (std::abs(hx) + std::abs(hy));
}

}  // namespace

Index blocked_crossings(const Grid& g, const Streamline& path) {
  const auto& s = g.shape();
  if (s.dims() != 2) throw InputError("--verify: 2-D maps only");
  Index crossings = 0;
  for (Index i = 0; i + 1 < path.size(); ++i) {
    const double ax = path.point(i)[0], ay = path.point(i)[1];
    double bx = path.point(i + 1)[0], by = path.point(i + 1)[1];
    if (s.periodic(0)) bx = ax + std::remainder(bx - ax, static_cast<double>(s.extent(0)));
    if (s.periodic(1)) by = ay + std::remainder(by - ay, static_cast<double>(s.extent(1)));
    bool hit = false;
    for (auto y = static_cast<Index>(std::floor(std::min(ay, by))) - 1;
         y <= static_cast<Index>(std::ceil(std::max(ay, by))) + 1 && !hit; ++y)
      for (auto x = static_cast<Index>(std::floor(std::min(ax, bx))) - 1;
           x <= static_cast<Index>(std::ceil(std::max(ax, bx))) + 1 && !hit; ++x) {
        Index cx = x, cy = y;
        if (s.periodic(0)) cx = ((x % s.extent(0)) + s.extent(0)) % s.extent(0);
        if (s.periodic(1)) cy = ((y % s.extent(1)) + s.extent(1)) % s.extent(1);
        const bool outside = cx < 0 || cy < 0 || cx >= s.extent(0) || cy >= s.extent(1);
        const bool blocked = outside || is_blocked(g.at(std::vector<Index>{cx, cy}));
        hit = blocked &&
              segment_meets_open_square(ax, ay, bx, by, static_cast<double>(x), static_cast<double>(y));
      }
    crossings += hit;
  }
  return crossings;
}

}  // namespace hfgrid
