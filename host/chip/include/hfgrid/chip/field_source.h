// Fields read from the chip, for the planner (docs/chip-driver.md, "ChipFieldSource").
//
// One settle per boundary condition: the map (goals placed) is placed on the array
// (chip/array_map.h), every obstacle takes the condition's kind, the settle time is the host's bound
// (chip/settle.h) unless fixed, and the map's rectangle is read by one burst. An ADC code c of a
// B-bit ratiometric SAR (docs/chip.md, ADC) says phi in [c, c + 1) / 2^B, so the field is
//     u = 1 - phi = 1 - (c + 1/2) / 2^B   on free cells,
// u = 1 on goals and u = 0 on blocked cells (the planner's own conventions, planning_field.h).
// A code 2^B - 1 (the top code) means 1 - phi < 1 LSB: the field says nothing there.
//
// Two ways to plan on it:
//  - field(): a PlanningField for the host's streamline planner; with BoundaryMix::Mixed two
//    settles (Dirichlet, then Neumann) are combined on the host, k phi_D + (1 - k) phi_N (eq. 9
//    of Connolly & Grupen 1993), as the digital planner combines its components (directions).
//  - follow_descent(): the chip's own path follower, the descent step unit (one settle, k = 0 or
//    1), with the paper's neighbourhood search (§3) on the host where the unit finds no lower
//    neighbour: a breadth-first search over the plateau of equal codes for a lower cell.
//
// Plateaus. A plateau below the top code is a flat region of the field itself (a Neumann dead
// end: phi_N is constant there) and is searched to its end, as the digital planner does. A
// plateau at the top code is where 1 - phi < 1 LSB: the chip's field says nothing there, and
// a search across it is a breadth-first search of the map, not planning on the field. It is
// allowed `plateau_search_cells` cells (default 64, 1/64 of the 64x64 array: the few cells next
// to the ring far from the goal, where 1 - phi_N falls below an LSB); beyond that the query
// fails with the reason "1 - phi below one LSB". Along a path u only grows (streamline steps
// never go down in u, escapes land higher), so only the start can lie on a top-code plateau.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hfgrid/chip/driver.h"
#include "hfgrid/chip/settle.h"
#include "hfgrid/core/field.h"
#include "hfgrid/core/grid.h"
#include "hfgrid/planner/planning_field.h"
#include "hfgrid/planner/streamline.h"

namespace hfgrid {

struct ChipFieldParams {
  ChipAnalogSpec spec;
  double error_lsb = 0.5;           ///< settle target, LSB (chip/settle.h)
  std::uint64_t settle_cycles = 0;  ///< fixed settle length; 0: the host's bound
  double settle_margin = 1.0;       ///< multiplies the bound (>= 1)
  Index plateau_search_cells = 64;  ///< cells a search may cross on a top-code plateau
};

/// One settle and readout.
struct ChipReadout {
  CellKind obstacle = CellKind::DirichletObstacle;
  SettleBound bound;                 ///< the host's bound for this map (computed even when fixed)
  std::uint64_t settle_cycles = 0;   ///< cycles programmed
  std::vector<std::uint32_t> codes;  ///< per map cell (x fastest)
};

/// A path of the descent unit (cell centres of the map).
struct ChipDescentPath {
  bool reached = false;
  bool saturated = false;  ///< failed on a top-code plateau: 1 - phi below one LSB
  std::string reason;
  std::vector<Index> cells;  ///< map cells visited, start first
  Index steps = 0;           ///< descent-unit steps
  Index escapes = 0;         ///< plateau searches
  double length_cells = 0.0;
  Streamline as_streamline(const GridShape& shape) const;
};

class ChipFieldSource {
 public:
  ChipFieldSource(ChipDriver& driver, ChipFieldParams params);

  /// Programs `grid` (the planner's grid, goals placed; 2-D, fits the array) with every obstacle
  /// of kind `obstacle`, settles and reads the map's rectangle.
  ChipReadout settle_and_read(const Grid& grid, CellKind obstacle);
  /// The planner's field from one (Dirichlet or Neumann) or two (Mixed) settles.
  PlanningField field(const Grid& grid, BoundaryMix mix, double k);
  /// The readouts of the last field() call (one or two).
  const std::vector<ChipReadout>& readouts() const { return readouts_; }

  /// The planner's field from readouts already taken: one (Dirichlet or Neumann) or, for Mixed,
  /// a Dirichlet and a Neumann one (in this order).
  static PlanningField make_field(const Grid& grid, BoundaryMix mix, double k,
                                  const std::vector<ChipReadout>& rd, unsigned adc_bits);
  /// u = 1 - phi per map cell from the codes (see the header comment).
  static std::vector<Wide> codes_to_u(const Grid& grid, const std::vector<std::uint32_t>& codes,
                                      unsigned adc_bits);
  /// The cells a breadth-first search from `cell` visits on its top-code plateau before it meets
  /// an enterable cell with a lower code or a goal: 0 when the cell is not at the top code; more
  /// than `limit` (limit + 1) when none is met within `limit` cells.
  static Index top_plateau_cells(const Grid& grid, const std::vector<std::uint32_t>& codes, Index cell,
                                 unsigned adc_bits, Index limit);
  const ChipFieldParams& params() const { return params_; }

  /// Follows the descent unit from `start` on the map programmed by the last settle_and_read
  /// (whose codes feed the plateau search). `max_steps` 0: 4 per map cell.
  ChipDescentPath follow_descent(const Grid& grid, const ChipReadout& readout, const Coord& start,
                                 Index max_steps = 0);

  ChipDriver& driver() { return driver_; }

 private:
  ChipDriver& driver_;
  ChipFieldParams params_;
  std::vector<ChipReadout> readouts_;
};

}  // namespace hfgrid
