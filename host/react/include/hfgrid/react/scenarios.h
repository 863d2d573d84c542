// Reactive-planning scenarios (docs/reactive.md): the paper's Fig. 7 and Fig. 8 set-ups drawn on
// 48 x 48 grids, and a seeded random family (a known map plus hidden obstacles).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "hfgrid/core/grid.h"
#include "hfgrid/react/simulation.h"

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

/// One episode of the random family.
struct ReactFamilyEpisode {
  std::uint64_t seed = 0;
  ReactScenario scenario;
  ReactResult result;
};

/// The family's episodes and their totals.
struct ReactFamilyResult {
  std::vector<ReactFamilyEpisode> episodes;
  long reached = 0, entered_obstacle = 0, worst_stall_steps = 0, worst_contact_run = 0;
  long fallback_directions = 0, watchdog_steps = 0, steps = 0;
  double wall_s = 0.0;  ///< sum of the episodes' wall times
  /// Every episode reached its goal and none entered a true obstacle (every family scenario is
  /// reachable in its true world: react_random_scenario checks it by BFS).
  bool ok() const { return reached == static_cast<long>(episodes.size()) && entered_obstacle == 0; }
};

/// Runs the seeded random family: seeds first .. first + count - 1 on `size` x `size` grids, each
/// episode with `params` (its field backend included: one chip may serve them all). `on_episode`,
/// when set, sees each episode as it ends (progress). InputError for count outside 1..100000 or
/// size outside 8..1024.
ReactFamilyResult run_react_family(std::uint64_t first, long count, Index size, const ReactParams& params,
                                   const std::function<void(const ReactFamilyEpisode&)>& on_episode = {});

}  // namespace hfgrid
