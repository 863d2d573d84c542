// The emulated chip as the CLI opens it: co-simulation options, the EmulatedChip (one per
// process), its irq line, the host driver and the field source. Used by `hfgrid cosim` and
// `hfgrid plan|react --backend chip` (defined in cmd_cosim.cpp).
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hfgrid/emulator/process.h"
#include "hfgrid/host/chip_driver.h"
#include "hfgrid/host/chip_field_source.h"

namespace hfgrid::cosim {
class EmulatedChip;
}

namespace hfgrid::cli {

struct ChipOptions {
  unsigned array = 64;
  unsigned adc_bits = 12;
  std::string mode = "time";
  double clock_hz = 100e6;
  std::string model = "linear";
  std::string process = "2um";
  std::optional<std::uint64_t> mismatch_seed;
  bool ideal_clamps = false;
  unsigned gate_code = 255;         ///< GATE_DAC code the driver programs (255: the preset's R_on)
  std::uint64_t settle_cycles = 0;  ///< 0: the driver's bound
  double settle_margin = 1.0;
  Index plateau_search_cells = 64;  ///< ChipFieldParams::plateau_search_cells
  std::string vcd;
  std::vector<Index> traced_nodes;
  /// kT/C noise at the sample-and-hold, seeded (CosimConfig::noise_seed); none when empty.
  std::optional<std::uint64_t> noise_seed;
  emulator::EmulatorParams::LinearSolver solver = emulator::EmulatorParams::LinearSolver::Auto;
};

/// Adds --array, --adc-bits, --mode, --clock-hz, --model, --process, --mismatch-seed,
/// --ideal-clamps, --gate-code, --settle-cycles, --settle-margin (and --vcd when `vcd`).
void add_chip_options(CLI::App& cmd, ChipOptions& o, bool vcd);
/// For a command run with --backend digital: InputError "OPT: goes with --backend chip" for the
/// first of add_chip_options' options (--vcd aside) or of `extra` that was given.
void reject_chip_options(const CLI::App& cmd, std::initializer_list<const char*> extra);

/// An open emulated chip with its driver.
class ChipSession {
 public:
  /// Validates the options (InputError naming the option) and elaborates the chip.
  explicit ChipSession(const ChipOptions& o);
  ~ChipSession();
  ChipSession(const ChipSession&) = delete;
  ChipSession& operator=(const ChipSession&) = delete;

  cosim::EmulatedChip& chip() { return *chip_; }
  ChipDriver& driver() { return *driver_; }
  ChipFieldSource& source() { return *source_; }
  const ChipAnalogSpec& spec() const { return spec_; }
  /// V_high of the programmed clamp DAC code, volts.
  double v_high_volt() const;
  /// Clock cycles simulated since the reset.
  std::uint64_t chip_cycles() const;

 private:
  std::unique_ptr<cosim::EmulatedChip> chip_;
  std::unique_ptr<ChipIrq> irq_;
  std::unique_ptr<ChipDriver> driver_;
  std::unique_ptr<ChipFieldSource> source_;
  ChipAnalogSpec spec_;
};

}  // namespace hfgrid::cli
