// The co-simulation scoreboard: independent references for what the emulated chip reads out.
//  (a) the digital solution (CHOLMOD, hfgrid::core compute_field) quantised to the ADC;
//  (b) the emulator on its own: a fresh Emulator of the same network run until settled, and a
//      replay of the chip's configuration history checked against every sample instant.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hfgrid/core/grid.h"
#include "hfgrid/cosim/analog_engine.h"

namespace hfgrid::tb {

/// Cells whose readout means something: not Neumann obstacles, and joined through non-Neumann
/// cells to a clamp or to the ring (a region enclosed by Neumann walls floats: its voltage is
/// the charge it kept, and the digital reference puts it at phi = 1 by convention).
std::vector<char> scored_cells(const Grid& grid);

/// Signed code differences (chip - reference) over the scored cells, and their distribution.
struct LsbErrors {
  std::vector<long> diff;
  long max_abs() const;
  double mean() const;
  double rms() const;
  /// The q-quantile of |diff| (q in [0, 1]).
  long abs_quantile(double q) const;
  /// "n=4096 max=1 mean=0.01 rms=0.2 p99=1 | -1:12 0:4070 +1:14"
  std::string summary() const;
};
LsbErrors lsb_errors(const std::vector<std::uint32_t>& chip_codes,
                     const std::vector<std::uint32_t>& ref_codes, const std::vector<char>& scored);

/// (a) phi = 1 - u from CHOLMOD for the grid as given (its obstacle kinds), times V_high,
/// quantised as the chip's ADC does.
std::vector<std::uint32_t> reference_codes_cholmod(const Grid& grid, double v_high_volt, unsigned adc_bits);

/// (b) a fresh emulator of `grid` with the DAC codes, settled to tol_volt from its own start;
/// quantised voltages. Also returns the DC voltages.
std::vector<std::uint32_t> reference_codes_emulator(const Grid& grid, unsigned gate_code, unsigned clamp_code,
                                                    const emulator::EmulatorParams& params, unsigned adc_bits,
                                                    double tol_volt, std::vector<double>* volts = nullptr);

/// (b) the chip's configuration log replayed in a fresh emulator; at each recorded sample instant
/// after the last configuration change the replayed voltage of the node is compared with the one
/// the analog core sampled. Returns the largest difference (volts) and the samples compared.
double replay_max_diff_volt(const cosim::ConfigLog& log, const std::vector<cosim::SampleRecord>& samples,
                            const emulator::EmulatorParams& params, std::size_t* compared);

}  // namespace hfgrid::tb
