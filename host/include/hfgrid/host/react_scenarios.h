// Reactive-planning scenarios (docs/reactive.md): the paper's Fig. 7 and Fig. 8 set-ups drawn on
// 48 x 48 grids, and a seeded random family (a known map plus hidden obstacles).
#pragma once

#include <cstdint>

#include "hfgrid/core/grid.h"

namespace hfgrid {

struct ReactScenario {
  Grid truth;  ///< the true world
  Grid known;  ///< what the model knows at the start (a subset of truth's obstacles)
  Coord start, goal;
};

/// Fig. 7 (§4.2): a room with known obstacles, and new obstacles (a wall segment and a block)
/// across the straight run from start to goal. The field is meant never to be recomputed.
ReactScenario react_fig7_scenario();

/// Fig. 8 (§4.3): two channels around a central island; the lower (shorter) channel, which the
/// known field uses, is fully blocked by an unsensed wall, so only the upper one leads to the goal.
ReactScenario react_fig8_scenario();

/// A seeded random scenario on a `size` x `size` grid: random known rectangles, random hidden
/// rectangles, start and goal drawn until the true world connects them (BFS).
ReactScenario react_random_scenario(std::uint64_t seed, Index size = 32);

}  // namespace hfgrid
