// MovingAI scenario sets planned through the chip (the acceptance of planning through the chip;
// docs/chip-driver.md).
//
// Each scenario is downscaled with the map (chip/array_map.h). A scenario is planned only when its
// scaled endpoints are distinct free cells of one component; the others are counted as
// not scalable. Fields are read from the chip once per distinct scaled goal (one settle for a
// Dirichlet or Neumann field, two for Mixed) and every weight k is planned on them.
//
// Outcome per query:
//  - reached: the path ends in the goal;
//  - field_guided: reached, and the start's top-code plateau (1 - phi < 1 LSB in every component
//    the weight uses) is crossed within plateau_search_cells (chip/field_source.h): beyond that a
//    path that arrives was found by the breadth-first search, not by the field. The acceptance
//    counts field_guided.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "hfgrid/chip/field_source.h"
#include "hfgrid/core/map_io.h"

namespace hfgrid {

enum class ChipPathMode {
  Streamline,  ///< the host's streamline planner on the field read from the chip
  Descent,     ///< the chip's descent step unit (k = 0 or 1 only)
};
ChipPathMode parse_chip_path_mode(const std::string& text, const std::string& what = "--chip-path");
const char* to_string(ChipPathMode m);

struct ChipScenarioResult {
  Scenario scenario;  ///< the original (fine) scenario
  Coord start, goal;  ///< scaled
  bool reached = false, field_guided = false, saturated = false;
  std::string reason;
  Index escapes = 0;
  Index top_plateau_cells = 0;  ///< cells searched on the start's top-code plateau (streamline)
  double length_cells = 0.0;    ///< scaled cells
};

struct ChipScenarioRun {
  double k = 0.0;
  std::vector<ChipScenarioResult> results;
  Index planned = 0, reached = 0, field_guided = 0, saturated = 0, escapes = 0;
  std::map<std::string, Index> failure_reasons;  ///< reason class -> count (not field-guided)
};

struct ChipScenarioReport {
  Index scenarios = 0;     ///< given
  Index not_scalable = 0;  ///< endpoints blocked, equal or disconnected after scaling
  std::map<std::string, Index> not_scalable_reasons;
  Index settles = 0;
  std::uint64_t settle_cycles = 0;  ///< summed
  std::uint64_t max_settle_cycles = 0;
  std::vector<ChipScenarioRun> runs;  ///< one per weight
};

/// The top-code plateau cells at `start` over the weighted components (the fewest; see
/// ChipFieldSource::top_plateau_cells), limit + 1 when every weighted component is saturated
/// beyond `limit`.
Index start_plateau_cells(const Grid& grid, const std::vector<ChipReadout>& readouts, BoundaryMix mix,
                          double k, Index start, unsigned adc_bits, Index limit);

/// Plans `scenarios` of `fine_map` (checked against it; errors name `scen_path`) downscaled by
/// `factor` through `source`. `ks`: weights (Mixed) — for Dirichlet/Neumann the single weight
/// 1 or 0. Descent mode needs Dirichlet or Neumann. `complete`: per scaled goal, successive goal
/// expansion (chip/complete.h; Dirichlet only) instead of one settle, and each path the chip's
/// descent across its rounds (the snapshots' steps, or the descent unit in descent mode): no
/// plateau search, so a reached path is field-guided. `progress(done, total)` is called after each
/// settle (each round set of a goal with `complete`).
ChipScenarioReport run_chip_scenarios(ChipFieldSource& source, const Grid& fine_map,
                                      const std::vector<Scenario>& scenarios, const std::string& scen_path,
                                      Index factor, BoundaryMix mix, const std::vector<double>& ks,
                                      ChipPathMode mode, bool complete = false,
                                      const std::function<void(std::size_t, std::size_t)>& progress = {});

/// One CSV row per query of `rep` (hfgrid/core/csv.h): map, line, bucket, start_x, start_y,
/// goal_x, goal_y (fine cells), scaled_start_x, scaled_start_y, scaled_goal_x, scaled_goal_y, bc, k,
/// chip_path, complete, reached, field_guided, saturated, length (scaled cells), optimal_length
/// (fine cells), escapes, reason. Scenarios that do not survive the scaling are not queries and
/// have no row (ChipScenarioReport::not_scalable counts them).
std::string chip_scenario_csv(const std::string& map, const ChipScenarioReport& rep, BoundaryMix mix,
                              ChipPathMode mode, bool complete);

}  // namespace hfgrid
