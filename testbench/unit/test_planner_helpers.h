// Helpers of the planner tests: independent references (BFS reachability, an exact
// separating-axis segment/box test) written without the planner's code.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "hfgrid/core/grid.h"
#include "hfgrid/core/map_io.h"
#include "hfgrid/planner/streamline.h"

namespace hfgrid::test {

/// Breadth-first reachability of a goal from every cell (2n neighbours, periodic wrap), written
/// from coordinates rather than with GridShape::neighbor.
inline std::vector<char> bfs_reaches_goal(const Grid& g) {
  const auto& s = g.shape();
  std::vector<char> seen(static_cast<std::size_t>(g.size()), 0);
  std::vector<Index> q;
  for (Index c = 0; c < g.size(); ++c)
    if (g[c] == CellKind::Goal) {
      seen[static_cast<std::size_t>(c)] = 1;
      q.push_back(c);
    }
  for (std::size_t h = 0; h < q.size(); ++h) {
    const Coord c = s.coord(q[h]);
    for (int a = 0; a < s.dims(); ++a)
      for (int d : {-1, 1}) {
        Coord nb = c;
        nb[static_cast<std::size_t>(a)] += d;
        const Index e = s.extent(a);
        if (s.periodic(a)) nb[static_cast<std::size_t>(a)] = (nb[static_cast<std::size_t>(a)] + e) % e;
        if (nb[static_cast<std::size_t>(a)] < 0 || nb[static_cast<std::size_t>(a)] >= e) continue;
        const Index i = s.index(nb);
        const CellKind k = g[i];
        if (seen[static_cast<std::size_t>(i)] || k == CellKind::DirichletObstacle ||
            k == CellKind::NeumannObstacle || k == CellKind::Source)
          continue;
        seen[static_cast<std::size_t>(i)] = 1;
        q.push_back(i);
      }
  }
  return seen;
}

/// `n` scenarios on a 2-D `map` with start and goal drawn uniformly among its free cells
/// (std::mt19937_64 seeded with `seed`), lines numbered from 2 as in a .scen file.
inline std::vector<Scenario> random_scenarios(const Grid& map, std::size_t n, std::uint64_t seed) {
  std::vector<Scenario> scen;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<Index> px(0, map.shape().extent(0) - 1), py(0, map.shape().extent(1) - 1);
  auto free_cell = [&] {
    for (;;) {
      Coord c{px(rng), py(rng)};
      if (map.at(c) == CellKind::Free) return c;
    }
  };
  while (scen.size() < n) {
    Scenario s;
    s.width = map.shape().extent(0);
    s.height = map.shape().extent(1);
    s.line = static_cast<long>(scen.size()) + 2;
    s.start = free_cell();
    s.goal = free_cell();
    scen.push_back(s);
  }
  return scen;
}

/// Separating-axis test (Ericson, "Real-Time Collision Detection", §5.3.3): does the segment
/// a -> b meet the open square (cx +- 0.5, cy +- 0.5)? Touching its boundary does not count.
inline bool segment_meets_open_square(std::array<double, 2> a, std::array<double, 2> b, double cx,
                                      double cy) {
  const double mx = 0.5 * (a[0] + b[0]) - cx, my = 0.5 * (a[1] + b[1]) - cy;  // segment midpoint, box frame
  const double hx = 0.5 * (b[0] - a[0]), hy = 0.5 * (b[1] - a[1]);            // half extent
  const double adx = std::abs(hx), ady = std::abs(hy);
  if (std::abs(mx) >= 0.5 + adx) return false;
  if (std::abs(my) >= 0.5 + ady) return false;
  // the segment's normal axis
  if (std::abs(mx * hy - my * hx) >= 0.5 * (ady + adx)) return false;
  return true;
}

/// Every segment of a 2-D path against every blocked cell (and the ghost ring) near it;
/// periodic axes unwrapped to the nearest image. Returns a description of the first crossing.
inline std::string first_blocked_crossing(const Grid& g, const Streamline& path) {
  const auto& s = g.shape();
  for (Index i = 0; i + 1 < path.size(); ++i) {
    std::array<double, 2> a{path.point(i)[0], path.point(i)[1]};
    std::array<double, 2> b{path.point(i + 1)[0], path.point(i + 1)[1]};
    for (int ax = 0; ax < 2; ++ax)
      if (s.periodic(ax)) {
        const double e = static_cast<double>(s.extent(ax));
        b[static_cast<std::size_t>(ax)] =
            a[static_cast<std::size_t>(ax)] +
            std::remainder(b[static_cast<std::size_t>(ax)] - a[static_cast<std::size_t>(ax)], e);
      }
    const auto x0 = static_cast<Index>(std::floor(std::min(a[0], b[0]))) - 1;
    const auto x1 = static_cast<Index>(std::ceil(std::max(a[0], b[0]))) + 1;
    const auto y0 = static_cast<Index>(std::floor(std::min(a[1], b[1]))) - 1;
    const auto y1 = static_cast<Index>(std::ceil(std::max(a[1], b[1]))) + 1;
    for (Index y = y0; y <= y1; ++y)
      for (Index x = x0; x <= x1; ++x) {
        Index cx = x, cy = y;
        if (s.periodic(0)) cx = ((x % s.extent(0)) + s.extent(0)) % s.extent(0);
        if (s.periodic(1)) cy = ((y % s.extent(1)) + s.extent(1)) % s.extent(1);
        const bool outside = cx < 0 || cy < 0 || cx >= s.extent(0) || cy >= s.extent(1);
        bool blocked = outside;
        if (!outside) {
          const CellKind k = g.at(std::vector<Index>{cx, cy});
          blocked =
              k == CellKind::DirichletObstacle || k == CellKind::NeumannObstacle || k == CellKind::Source;
        }
        if (blocked && segment_meets_open_square(a, b, static_cast<double>(x), static_cast<double>(y)))
          return "segment " + std::to_string(i) + " (" + std::to_string(a[0]) + "," + std::to_string(a[1]) +
                 ")->(" + std::to_string(b[0]) + "," + std::to_string(b[1]) + ") enters cell " +
                 std::to_string(cx) + "," + std::to_string(cy);
      }
  }
  return {};
}

/// Is the last point of the path inside (the closed box of) a goal cell?
inline bool ends_in_goal(const Grid& g, const Streamline& path) {
  const auto p = path.point(path.size() - 1);
  Coord c;
  for (int a = 0; a < g.dims(); ++a) {
    Index x = static_cast<Index>(std::lround(p[static_cast<std::size_t>(a)]));
    if (g.shape().periodic(a)) x = ((x % g.shape().extent(a)) + g.shape().extent(a)) % g.shape().extent(a);
    c.push_back(x);
  }
  return g.shape().contains(c) && g.at(c) == CellKind::Goal;
}

}  // namespace hfgrid::test
