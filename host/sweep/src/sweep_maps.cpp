// The maps of sweep runs (sweep_config.h): the generated families, street maps scaled onto the
// array, and the goal cell.
#include "hfgrid/sweep/sweep_config.h"

#include <algorithm>

#include "hfgrid/core/error.h"
#include "hfgrid/core/grid_algorithms.h"
#include "hfgrid/core/map_generator.h"

namespace hfgrid::sweep {

Grid scale_map(const Grid& src, Index n) { return resample_majority(src, n, n); }

Grid build_map(const MapSpec& map, Index n) {
  switch (map.family) {
    case MapFamily::Empty: return generate_empty({n, n});
    case MapFamily::Random: return generate_random({n, n}, map.density, map.seed);
    case MapFamily::Maze: {
      if (!map.closed) return generate_maze({n, n}, map.corridor_width, 0, MazeStyle::Serpentine);
      // The maze of side n - 2 inside a wall frame, a Source in the last room of the serpentine
      // (map_generator.h: rooms at pitch w + 1, boustrophedon rows; the last row runs left to
      // right when the room count per axis is odd).
      const Index inner = n - 2, w = map.corridor_width, rooms = (inner + 1) / (w + 1);
      const Grid m = generate_maze({inner, inner}, w, 0, MazeStyle::Serpentine);
      Grid g(GridShape({n, n}), CellKind::DirichletObstacle);
      for (Index y = 0; y < inner; ++y)
        for (Index x = 0; x < inner; ++x) g[(x + 1) + n * (y + 1)] = m[x + inner * y];
      const Index rx = rooms % 2 == 1 ? rooms - 1 : 0, ry = rooms - 1;
      const Index sx = 1 + rx * (w + 1) + (rooms % 2 == 1 ? w - 1 : 0), sy = 1 + ry * (w + 1) + w - 1;
      g[sx + n * sy] = CellKind::Source;
      return g;
    }
    case MapFamily::Street: {
      if (!map.source) throw InputError("street map " + map.file + ": not loaded");
      return scale_map(*map.source, n);
    }
  }
  throw InputError("unknown map family");
}

Index choose_goal(const Grid& map, GoalPlacement placement) {
  if (placement == GoalPlacement::None) return -1;
  const Index w = map.shape().extent(0), h = map.shape().extent(1);
  // The goal goes into the largest 4-connected free component (the first on ties), so that the
  // reachable set is the bulk of the map, not a courtyard.
  const ComponentLabels comps =
      label_components(map.shape(), [&map](Index c) { return map[c] == CellKind::Free; });
  if (comps.count() == 0) throw InputError("the map has no free cell for the goal");
  const auto largest =
      static_cast<Index>(std::max_element(comps.size.begin(), comps.size.end()) - comps.size.begin());
  Index best = -1;
  double best_d = 0.0;
  for (Index y = 0; y < h; ++y)
    for (Index x = 0; x < w; ++x) {
      const Index c = x + w * y;
      if (comps.of(c) != largest) continue;
      const double dx = placement == GoalPlacement::Center
                            ? 2.0 * static_cast<double>(x) - static_cast<double>(w - 1)
                            : static_cast<double>(x);
      const double dy = placement == GoalPlacement::Center
                            ? 2.0 * static_cast<double>(y) - static_cast<double>(h - 1)
                            : static_cast<double>(y);
      const double d = dx * dx + dy * dy;
      if (best < 0 || d < best_d) best = c, best_d = d;
    }
  return best;
}

}  // namespace hfgrid::sweep
