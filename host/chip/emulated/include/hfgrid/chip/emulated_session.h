// The emulated chip opened for the host: the co-simulated chip (rtl + analog core in one SystemC
// simulation, hfgrid::cosim::EmulatedChip, one per process), the host driver on its bus and irq
// line, and the chip's field source. Used by `hfgrid cosim`, `hfgrid plan|react --backend chip`,
// the co-simulated sweep runs and the Python module alike. docs/chip-driver.md.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hfgrid/chip/driver.h"
#include "hfgrid/chip/field_source.h"
#include "hfgrid/chip/settle.h"
#include "hfgrid/emulator/emulator.h"

namespace hfgrid::cosim {
class EmulatedChip;
}

namespace hfgrid {

/// How the emulated chip is built and driven. Each field has the CLI option of the same name
/// (`--array`, `--adc-bits`, ...); errors name those options.
struct EmulatedChipOptions {
  unsigned array = 64;           ///< array size N (N x N cells): a built size (rtl/built_chips.h)
  unsigned adc_bits = 12;        ///< 8, 10 or 12
  unsigned adcs = 1;             ///< SAR converters working in parallel: 1..256 dividing `array`
  std::string mode = "time";     ///< analog core stepping: time | cycle
  double clock_hz = 100e6;       ///< PCLK, hertz
  std::string model = "linear";  ///< channel model: linear | mosfet
  std::string process = "2um";   ///< process preset: 2um | 65nm
  std::optional<std::uint64_t> mismatch_seed;
  bool ideal_clamps = false;
  /// node | rail (docs/analog-model.md, "Clamp topology"); the emulator's default
  std::string clamp_topology = emulator::to_string(emulator::EmulatorParams{}.clamp_topology);
  unsigned gate_code = 255;         ///< GATE_DAC code the driver programs (255: the preset's R_on)
  std::uint64_t settle_cycles = 0;  ///< 0: the driver's bound
  double settle_margin = 1.0;       ///< the driver's bound times this (>= 1)
  Index plateau_search_cells = 64;  ///< ChipFieldParams::plateau_search_cells
  std::string vcd;                  ///< VCD file of the run (empty: none)
  std::vector<Index> traced_nodes;  ///< analog nodes traced into the VCD
  /// kT/C noise at the sample-and-hold, seeded (CosimConfig::noise_seed); none when empty.
  std::optional<std::uint64_t> noise_seed;
  /// How the host reaches the registers: apb (pin-level AMBA 3 APB transfers) or tlm (the chip's
  /// TLM-2.0 target socket, each transaction one APB transfer: the same registers and cycles;
  /// docs/cosim.md, "TLM-2.0 target socket").
  std::string host_bus = "apb";
  emulator::EmulatorParams::LinearSolver solver = emulator::EmulatorParams::LinearSolver::Auto;
};

/// The analog parameters of the emulated chip's array (process preset, model, mismatch, clamps,
/// linear solver), validated. InputError names the option.
emulator::EmulatorParams emulated_analog_params(const EmulatedChipOptions& o);

/// The datasheet figures of the emulated chip at gate DAC code `gate_code` (the channel's
/// worst-case on-resistance over the operating range, for the settle bound; derivation in the
/// source and docs/chip-driver.md). InputError when a channel may have no overdrive.
ChipAnalogSpec emulated_chip_spec(const emulator::EmulatorParams& p, unsigned gate_code, double clock_hz);

/// An open emulated chip with its driver and field source.
class ChipSession {
 public:
  /// Validates the options (InputError naming the option) and elaborates the chip (hfgrid::Error
  /// when a chip was already elaborated in this process: SystemC allows one).
  explicit ChipSession(const EmulatedChipOptions& o);
  ~ChipSession();
  ChipSession(const ChipSession&) = delete;
  ChipSession& operator=(const ChipSession&) = delete;

  cosim::EmulatedChip& chip() { return *chip_; }
  ChipDriver& driver() { return *driver_; }
  ChipFieldSource& source() { return *source_; }
  const ChipAnalogSpec& spec() const { return spec_; }
  /// The analog parameters the chip was built with (emulated_analog_params of the options).
  const emulator::EmulatorParams& analog_params() const { return analog_; }
  const EmulatedChipOptions& options() const { return options_; }
  /// V_high of the programmed clamp DAC code, volts.
  double v_high_volt() const;
  /// Clock cycles simulated since the reset.
  std::uint64_t chip_cycles() const;

 private:
  EmulatedChipOptions options_;
  std::unique_ptr<cosim::EmulatedChip> chip_;
  std::unique_ptr<ChipDriver> driver_;
  std::unique_ptr<ChipFieldSource> source_;
  ChipAnalogSpec spec_;
  emulator::EmulatorParams analog_;
};

}  // namespace hfgrid
