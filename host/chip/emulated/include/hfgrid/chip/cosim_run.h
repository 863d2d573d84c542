// One program-settle-readout run of the emulated chip through the host driver, scored against
// the digital reference solution quantised to the ADC (`hfgrid cosim`; docs/chip-driver.md).
#pragma once

#include <cstdint>
#include <vector>

#include "hfgrid/chip/emulated_session.h"
#include "hfgrid/core/field.h"
#include "hfgrid/core/grid.h"

namespace hfgrid {

struct CosimRequest {
  Grid map;  ///< the map as the chip holds it (downscaled, goals placed as Goal cells), 2-D
  BoundaryMix mix = BoundaryMix::Dirichlet;  ///< dirichlet, neumann, or mixed (one settle of each)
  double k = 0.5;                            ///< eq. (9) weight of the mixed error report
};

/// One settle of the run (one obstacle kind).
struct CosimSettle {
  CellKind obstacle = CellKind::DirichletObstacle;
  std::uint64_t settle_cycles = 0;  ///< what the driver settled for
  SettleBound bound;                ///< the driver's bound for this array image
  double settle_s = 0.0;            ///< last configuration change -> interrupt, seconds
  double emulator_half_lsb_s =
      0.0;                      ///< last change -> the emulator alone within 1/2 LSB, seconds (NaN: never)
  double max_lsb_error = 0.0;   ///< max |code + 1/2 - 2^bits phi_ref| over reachable free cells, LSB
  double max_code_error = 0.0;  ///< max |code - floor(2^bits phi_ref)|, codes
  /// The burst read-out of the map's cells (conversions and bus, from CTRL.BURST to the last
  /// code read), clock cycles; the chip's converters (ChipInfo::adc_lanes) work in parallel.
  std::uint64_t readout_cycles = 0;
  std::vector<std::uint32_t> codes;  ///< the codes read, the map's cells in raster order (x fastest)
};

struct CosimReport {
  ChipInfo info;
  std::vector<CosimSettle> settles;
  std::uint64_t cycles = 0;         ///< clock cycles since the reset
  double sim_time_s = 0.0;          ///< simulated time, seconds
  std::uint64_t settle_cycles = 0;  ///< sum over the settles
  double max_lsb_error = 0.0;
  double max_code_error = 0.0;
  double mixed_lsb_error =
      0.0;  ///< mixed: k phi_D + (1 - k) phi_N of the codes vs the reference (NaN otherwise)
  double settle_vs_emulator_ratio = 0.0;  ///< worst settle_s / emulator_half_lsb_s (NaN: none measured)
  std::uint64_t transfers = 0;            ///< APB transfers
};

/// Programs each obstacle kind's array image, settles it (the session's --settle-cycles, or the
/// driver's bound times the margin), burst-reads every map cell, and compares with CHOLMOD on the
/// same array image (ideal clamps) and with the emulator run alone. InputError for a map that is
/// not 2-D or does not fit the array; k outside [0, 1].
CosimReport run_cosim(ChipSession& session, const CosimRequest& request);

}  // namespace hfgrid
