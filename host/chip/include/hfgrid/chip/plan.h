// Path queries through the chip as one library call (`hfgrid plan --backend chip`, the Python
// module): the map downscaled onto the array, the field settled and read out by the chip, and the
// paths either streamlines of the host planner on that field or the chip's own descent unit.
// docs/chip-driver.md.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hfgrid/chip/complete.h"
#include "hfgrid/chip/field_source.h"
#include "hfgrid/chip/scenarios.h"
#include "hfgrid/planner/planner.h"

namespace hfgrid {

struct ChipPlanRequest {
  Grid map;                   ///< the map as loaded (fine cells)
  Index scale = 1;            ///< downscale_any_blocked factor onto the array
  std::vector<Coord> goals;   ///< fine coordinates
  std::vector<Coord> starts;  ///< fine coordinates
  BoundaryMix mix = BoundaryMix::Dirichlet;
  double k = 0.5;
  ChipPathMode mode = ChipPathMode::Streamline;
  bool validity = false;  ///< streamline mode: score every reachable cell on the chip's field
  /// Successive goal expansion (complete.h) instead of one settle: the paths are the chip's
  /// descent steps across the rounds (streamline mode: each round's snapshot; descent mode: the
  /// descent unit, round by round), no plateau search and no digital field. Dirichlet only.
  bool complete = false;
};

/// The host side of a chip plan, checked before any chip is opened: the coarse planner (grid and
/// goals set) and the scaled starts. InputError for a bad scale, goal or start (naming the
/// option), a start in an obstacle of the downscaled map, descent with mixed obstacles.
struct ChipPlanSetup {
  ChipPlanRequest request;
  Planner planner;
  std::vector<Coord> scaled_starts;
  std::vector<std::string> warnings;  ///< goals dropped
};
ChipPlanSetup prepare_chip_plan(ChipPlanRequest request);

struct ChipPlanQuery {
  PlanResult result;
  bool saturated = false;     ///< 1 - phi below one LSB over more than the plateau search at the start
  bool field_guided = false;  ///< reached, and not saturated: the chip's field led the way
  /// --complete: path steps taken from the chip's read-outs (all of them), of which the descent
  /// unit chose `unit_steps`; 0 otherwise.
  Index chip_steps = 0, unit_steps = 0;
};

struct ChipPlanResponse {
  std::vector<ChipPlanQuery> queries;        ///< one per start
  double field_s = 0.0;                      ///< program + settle + read-out, wall seconds
  std::vector<std::uint64_t> settle_cycles;  ///< per settle
  std::optional<ValidityReport> validity;
  std::optional<CompleteResult> complete;  ///< the protocol's result with --complete
  /// A reachable start not guided to a goal by the chip's field: the computation failed (exit 1).
  bool any_failed() const;
};

/// Settles the setup's map on the chip behind `source`, reads it out and plans every start.
/// The setup's planner keeps the chip's field (for pictures).
ChipPlanResponse plan_on_chip(ChipFieldSource& source, ChipPlanSetup& setup);

}  // namespace hfgrid
