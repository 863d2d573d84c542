#include "hfgrid/react/scenarios.h"

#include <algorithm>
#include <random>
#include <string>

#include "hfgrid/core/error.h"
#include "hfgrid/react/simulation.h"

namespace hfgrid {

namespace {

void fill_rect(Grid& g, Index x0, Index y0, Index x1, Index y1) {  // inclusive corners
  for (Index y = y0; y <= y1; ++y)
    for (Index x = x0; x <= x1; ++x) {
      const Coord c{x, y};
      if (g.shape().contains(c)) g.set(c, CellKind::DirichletObstacle);
    }
}

}  // namespace

ReactScenario react_fig7_scenario() {
  ReactScenario s;
  s.known = Grid(GridShape({48, 48}));
  fill_rect(s.known, 14, 4, 20, 12);  // known obstacles away from the straight run
  fill_rect(s.known, 28, 34, 34, 42);
  s.truth = s.known;
  fill_rect(s.truth, 16, 18, 17, 30);  // new: a wall segment across the run (head-on contact)
  fill_rect(s.truth, 30, 20, 35, 25);  // new: a block just below the run
  s.start = {5, 24};
  s.goal = {43, 24};
  return s;
}

ReactScenario react_fig8_scenario() {
  ReactScenario s;
  s.known = Grid(GridShape({48, 48}));
  fill_rect(s.known, 10, 12, 37, 33);  // the central island: upper channel y <= 11, lower y >= 34
  fill_rect(s.known, 0, 0, 47, 3);     // a thick top margin makes the upper channel the longer way
  s.truth = s.known;
  fill_rect(s.truth, 23, 34, 24, 47);  // unsensed obstacles filling the lower channel
  s.start = {4, 41};
  s.goal = {43, 41};
  return s;
}

ReactScenario react_random_scenario(std::uint64_t seed, Index size) {
  if (size < 8) throw InputError("react_random_scenario: size must be >= 8");
  std::mt19937_64 rng(seed);
  const auto uni = [&](Index lo, Index hi) { return std::uniform_int_distribution<Index>(lo, hi)(rng); };
  for (int attempt = 0; attempt < 1000; ++attempt) {
    ReactScenario s;
    s.known = Grid(GridShape({size, size}));
    const auto add_rects = [&](Grid& g, int count) {
      for (int i = 0; i < count; ++i) {
        const Index x = uni(0, size - 1), y = uni(0, size - 1);
        fill_rect(g, x, y, x + uni(0, size / 6), y + uni(0, size / 6));
      }
    };
    add_rects(s.known, 5);
    s.truth = s.known;
    add_rects(s.truth, 6);
    s.start = {uni(0, size - 1), uni(0, size - 1)};
    s.goal = {uni(0, size - 1), uni(0, size - 1)};
    const Index a = s.truth.shape().index(s.start), b = s.truth.shape().index(s.goal);
    if (a == b || is_blocked(s.truth[a]) || is_blocked(s.truth[b])) continue;
    if (std::abs(s.start[0] - s.goal[0]) + std::abs(s.start[1] - s.goal[1]) < size / 2) continue;
    if (!grid_connected(s.truth, a, b)) continue;
    return s;
  }
  throw InputError("react_random_scenario: no connected start/goal pair found for seed " +
                   std::to_string(seed));
}

ReactFamilyResult run_react_family(std::uint64_t first, long count, Index size, const ReactParams& p,
                                   const std::function<void(const ReactFamilyEpisode&)>& on_episode) {
  if (count < 1 || count > 100000) throw InputError("--random: COUNT must be in 1..100000");
  if (size < 8 || size > 1024) throw InputError("--random-size: must be in 8..1024");
  ReactFamilyResult out;
  for (long i = 0; i < count; ++i) {
    ReactFamilyEpisode e;
    e.seed = first + static_cast<std::uint64_t>(i);
    e.scenario = react_random_scenario(e.seed, size);
    const ReactScenario& sc = e.scenario;
    e.result = simulate_react(sc.truth, sc.known, sc.start, sc.goal, p,
                              "random scenario " + std::to_string(e.seed) + " (true)",
                              "random scenario " + std::to_string(e.seed) + " (known)");
    const ReactResult& r = e.result;
    out.reached += r.reached;
    out.entered_obstacle += r.entered_obstacle;
    out.worst_stall_steps = std::max(out.worst_stall_steps, r.worst_stall_steps);
    out.worst_contact_run = std::max(out.worst_contact_run, r.worst_contact_run);
    out.fallback_directions += r.fallback_directions;
    out.watchdog_steps += r.watchdog_steps;
    out.steps += r.steps;
    out.wall_s += r.wall_s;
    if (on_episode) on_episode(e);
    out.episodes.push_back(std::move(e));
  }
  return out;
}

}  // namespace hfgrid
