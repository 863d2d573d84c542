// Reactive planning on the chip (`hfgrid react --backend chip`, docs/reactive.md, "The chip backend"): the
// field the controller follows is read from the chip's array while the array re-settles in analog time.
//
// The chip holds the model (known map, goal, sensed obstacles; every obstacle of one kind,
// `obstacle`), placed at the array's origin (chip/array_map.h). At the start the model is programmed,
// settled for the host's bound (chip/settle.h) and the map read by one burst: the initial field is
// the settled one, as the digital backend starts from the converged CHOLMOD field.
//
// When cells are sensed, only the CELL_DATA words that changed are rewritten (ChipDriver's shadow).
// The array is not reset: the node voltages are the old field's (the emulator reconfigures with the
// voltages preserved, docs/cosim.md), and the array relaxes from them towards the new model's field
// in analog time. Each control step then lets `step_cycles` clock cycles of analog time pass
// (one SETTLE of that length) and reads the window of cells around the effector (a burst of
// (2 window)^2 cells at most) — the chip-side counterpart of `--iters-per-step` Jacobi sweeps:
// the effector follows a field that has not finished settling. When the settles since the change
// add up to the new model's bound, the whole map is read once and the field is settled again; no
// settle and no readout happen while the model is unchanged (the array holds its DC point).
//
// Directions: u = 1 - phi from the codes (ChipFieldSource::codes_to_u, code midpoints), the planner's
// multilinear direction on it (Neumann walls mirror their neighbours). Where the field resolves no
// direction — every code of the interpolation cell at the top code (1 - phi below one LSB, far from
// the goal) or equal codes — the direction comes from the host's wide-exponent field of the model
// (planning_field.h; the same fallback as the digital backend), counted in `fallback_directions`.
#pragma once

#include <cstdint>

#include "hfgrid/chip/field_source.h"
#include "hfgrid/react/simulation.h"

namespace hfgrid {

struct ReactChipParams {
  CellKind obstacle = CellKind::DirichletObstacle;  ///< kind of every obstacle on the chip
  std::uint64_t step_cycles = 0;  ///< analog time per control step, clock cycles (0: the bound)
  Index window = 2;               ///< cells read on each side of the effector's cell
};

/// What the chip did during one episode.
struct ReactChipStats {
  long settles = 0;                        ///< SETTLE commands (initial one included)
  std::uint64_t settle_cycles = 0;         ///< cycles of all settles
  long full_reads = 0;                     ///< whole-map bursts
  long window_reads = 0;                   ///< window bursts while re-settling
  std::uint64_t conversions = 0;           ///< ADC conversions
  std::size_t words_written = 0;           ///< CELL_DATA words written (programming and re-programming)
  long remodels = 0;                       ///< model changes sent to the chip
  std::uint64_t initial_bound_cycles = 0;  ///< the host's bound for the initial model
};

/// A field factory for ReactParams::field. `source` (its driver and analog spec) and `stats`
/// (may be null) must outlive the episode. InputError when the map does not fit the array or the
/// chip lacks Neumann cells.
ReactFieldFactory chip_react_field(ChipFieldSource& source, ReactChipParams params, ReactChipStats* stats);

}  // namespace hfgrid
