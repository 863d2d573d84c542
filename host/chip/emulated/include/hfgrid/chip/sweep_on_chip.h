// ADC-in-the-loop sweep runs (`"adc": ["cosim"]`, docs/sweeps.md): one run on the co-simulated
// chip, and the parent's side that runs each such run in a child process, because SystemC
// elaborates one EmulatedChip per process (docs/cosim.md).
#pragma once

#include <string>

#include "hfgrid/sweep/sweep_config.h"
#include "hfgrid/sweep/sweep_run.h"

namespace hfgrid::sweep {

/// Runs `run` (adc = cosim) on an EmulatedChip of its size and ADC width in this process (once
/// per process): per field part, the host driver programs the run's grid, settles for the
/// driver's bound (settle_bound, 1/2 LSB), reads every cell through the SAR ADC (burst), and the
/// codes go through the same descent check as the ideal path (sweep::measure_readout).
/// settling_time_s: when the emulator alone is within 1/2 LSB of the programmed configuration's
/// DC point (EmulatedChip::standalone_settling_time_s), from the last configuration change.
/// Chip failures are exceptions.
RunResult run_on_chip(const RunSpec& run, const SweepSettings& settings);

/// The line the child prints on stdout: "cosim-result: " followed by the result as JSON.
std::string cosim_result_line(const RunResult& r);
/// Parses that line's JSON (after the prefix). Throws hfgrid::Error on a malformed line.
RunResult parse_cosim_result(const std::string& json_text);
inline constexpr const char* kCosimResultPrefix = "cosim-result: ";

/// How the parent starts a child for one adc = cosim run: `executable sweep CONFIG --cosim-run
/// RUN_KEY` (the hfgrid CLI's child mode, whose side is run_on_chip + cosim_result_line), started
/// directly (no shell) with OMP_NUM_THREADS = omp_threads in its environment.
struct CosimChild {
  std::string executable;  ///< the hfgrid executable to start (an absolute or relative path)
  std::string config_path;
  int omp_threads = 1;
};

/// Runs the child and returns its result. A child that cannot be started, exits non-zero, dies,
/// or prints no result line gives status "error: cosim child ...: <its last line of output>"
/// (never an exception).
RunResult run_cosim_child(const CosimChild& child, const RunSpec& run, const SweepSettings& settings);

}  // namespace hfgrid::sweep
