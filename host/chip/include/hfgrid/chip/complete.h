// Completeness through the chip's own operations: successive goal expansion (docs/chip-driver.md,
// "A complete field through the chip").
//
// Why. The chip's descent on one read-out (lowest code among the 4 neighbours, strictly lower)
// reaches a goal only where 1 - phi is resolved: a Dirichlet field saturates exponentially with
// the distance from the goals (1 - phi ~ exp(-pi d / (w + 1)) in a corridor of width w), so beyond
// some band every cell reads the top code and the descent stops (docs/chip-limits.md §3).
//
// The protocol (only program, settle and read):
//   round r = 1, 2, ...: program the goal set G_{r-1} (G_0: the map's goals; G_{r-1} adds every
//   cell resolved before round r as a Goal cell), settle, read the band (the bounding box of the
//   unresolved reachable cells and their neighbours). On that one snapshot every unresolved cell
//   takes its descent step: to a neighbour in G_{r-1} if it has one (a goal cell is at ground by
//   construction, so it is below every other cell even where both read code 0), else to its
//   lowest free neighbour if that reads strictly lower. A cell whose chain of steps ends in
//   G_{r-1} is resolved in round r; its step is kept. Stop when no reachable cell is open.
//
// Termination and completeness: every unresolved reachable cell next to G_{r-1} steps into it, so
// each round resolves at least the whole frontier while reachable cells remain. Rounds are at most
// the largest 4-connected distance from the goals; the last round resolves nothing new only when
// every cell reachable from the goals is resolved (validity 100 %), whatever the noise, mismatch
// or ADC width. The chip's own field sets how many layers a round resolves: the band where
// 1 - phi stays above one LSB from the front.
//
// Paths: from a cell resolved in round r, follow the kept steps. Within round r the codes of the
// one snapshot strictly decrease, so the steps cannot cycle; a step into G_{r-1} enters a cell of
// an earlier round, so the round strictly decreases; every path ends at a goal of the map. Every
// step goes to a 4-neighbour that is free in the map (goals included), never across an obstacle.
//
// Boundary condition: Dirichlet obstacles. With Neumann obstacles a dead end is exactly flat (the
// pocket sits at the voltage of its mouth, every cell one code), so a round resolves one layer of
// it and rounds grow with the depth of every pocket; the Dirichlet wall keeps a strict gradient
// into each pocket. Mixed fields take a Neumann settle as well, hence the same refusal.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "hfgrid/chip/driver.h"
#include "hfgrid/chip/field_source.h"
#include "hfgrid/chip/settle.h"
#include "hfgrid/core/grid.h"

namespace hfgrid {

struct CompleteParams {
  /// The settle of each round's image: the spec and tolerance of the driver's bound, a fixed
  /// length or the bound's margin (a ChipFieldSource's params(); plateau_search_cells unused).
  ChipFieldParams field;
  std::function<std::uint64_t()> clock_cycles;  ///< the chip's clock count, for chip_time (optional)
};

/// One round of the protocol.
struct CompleteRound {
  Index resolved = 0;                ///< cells resolved in this round
  std::size_t words_written = 0;     ///< CELL_DATA words that programmed the previous round's cells
  std::uint64_t settle_cycles = 0;   ///< the settle of this round's image
  std::uint64_t program_cycles = 0;  ///< clock cycles of the programming (0 without clock_cycles)
  std::uint64_t readout_cycles = 0;  ///< clock cycles of the band's burst read-out (idem)
  unsigned band_x0 = 0, band_y0 = 0, band_x1 = 0, band_y1 = 0;  ///< the box read (map cells)
};

struct CompleteResult {
  /// Per map cell: 0 for a goal of the map, r >= 1 for a cell resolved in round r, -1 for a cell
  /// not resolved (blocked, or not reachable from a goal).
  std::vector<int> round_of_cell;
  /// Per map cell: the map cell its path steps to (-1 for goals and unresolved cells).
  std::vector<Index> next_cell;
  std::vector<CompleteRound> rounds;  ///< one settle each; every round resolves at least one cell
  Index reachable = 0;                ///< free cells 4-connected to a goal, goals excluded
  Index resolved = 0;                 ///< of those, resolved
  double validity_percent = 0.0;      ///< 100 resolved / reachable (100 with nothing to resolve)
  std::uint64_t chip_cycles = 0;      ///< clock cycles of the whole protocol (0 without clock_cycles)
  double chip_time_s = 0.0;           ///< chip_cycles / field.spec.clock_hz
  std::uint64_t settle_cycles = 0;    ///< the sum over the rounds
  std::size_t words_written = 0;      ///< the sum over the rounds
  /// The path of `cell` through the kept steps, the cell first and a goal last; empty for a cell
  /// that is not resolved.
  std::vector<Index> path(Index cell) const;
};

/// A path read with the chip's descent unit across the rounds (descend_complete).
struct CompleteDescent {
  std::vector<Index> cells;  ///< map cells, the start first, a goal of the map last
  Index unit_steps = 0;      ///< steps the descent unit chose (fresh conversions)
  Index snapshot_steps = 0;  ///< steps taken from the round's snapshot instead (see below)
};

/// Reads the paths of `starts` (map cells resolved by `result`) with the descent unit. The rounds'
/// images are programmed again from the last to the first: image r holds as goals the cells of
/// the rounds before r. While image r is settled, every path standing on a cell of round r steps
/// with the unit until it enters one of those goals. A unit step is taken when it goes to a map
/// cell of round r or earlier that this path has not visited in this round. A later round, a
/// revisit (fresh noise can reorder two codes the snapshot kept apart), a plateau or no
/// enterable neighbour ends the unit's part of the round: the path follows the snapshot's steps
/// of round r from there, which strictly decrease to an earlier round. So a path visits each
/// cell at most once per round through the unit, then a finite snapshot chain, and the round
/// strictly decreases: it cannot cycle and ends at a goal of the map.
std::vector<CompleteDescent> descend_complete(ChipDriver& driver, const Grid& map,
                                              const CompleteResult& result, const CompleteParams& params,
                                              const std::vector<Index>& starts);

/// Runs successive goal expansion on `map` (2-D, fits the chip's array, obstacles made Dirichlet
/// cells, at least one goal). InputError for a map that is not 2-D, does not fit, has no goal or
/// holds Neumann obstacles (the reason above); a bad settle margin.
CompleteResult complete_field(ChipDriver& driver, const Grid& map, const CompleteParams& params);

}  // namespace hfgrid
