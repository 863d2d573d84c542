// The emulated chip: the rtl (hfgrid::rtl::Chip, the digital part) and the analog core (the
// emulator's RC network in SystemC, analog_core.h) in one SystemC simulation, reached through a
// bus transport that runs real AMBA 3 APB transfers in the simulation. It is one implementation
// of the host-facing hfgrid::rtl::BusInterface (silicon behind a bus bridge would be another).
// docs/cosim.md describes the analog core, the event scheme and the two step modes.
//
// No SystemC in this header (pimpl): host code may include it without SystemC's headers. The
// chip as a SystemC module with a TLM-2.0 target socket, for a user's own platform, is TlmChip
// (tlm_chip.h, which does include SystemC).
//
// One EmulatedChip per process: SystemC elaborates one design per process and cannot start a
// second one after the first simulation ran. A second construction (even after the first chip
// was destroyed) throws hfgrid::Error.
//
// Time: the simulation is always paused 1 ps after a rising PCLK edge (the "host point"); every
// call below starts there and ends there. cycles() counts rising edges since the reset release.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hfgrid/core/grid.h"
#include "hfgrid/cosim/analog_engine.h"
#include "hfgrid/emulator/emulator.h"
#include "hfgrid/rtl/bus_interface.h"

namespace hfgrid::cosim {

/// How EmulatedChip's read() and write() reach the chip's registers (docs/cosim.md, "TLM-2.0
/// target socket"). Either way one AMBA 3 APB transfer runs on the chip's pins, with the same
/// cycles, values and PSLVERR.
enum class HostBus : std::uint8_t {
  Apb,  ///< the APB master inside the simulation, commanded by the host (apb_transport.h)
  Tlm,  ///< a TLM-2.0 initiator inside the simulation calls b_transport on the chip's target
        ///< socket, whose transactor runs the APB transfer
};
HostBus parse_host_bus(const std::string& text, const std::string& what = "--host-bus");
const char* to_string(HostBus bus);

struct CosimConfig {
  unsigned array = 64;     ///< array x array cells: a built size (rtl/built_chips.h)
  unsigned adc_bits = 12;  ///< 8, 10 or 12
  /// SAR converters working in parallel (K; 1..256 dividing `array`): converter x mod K serves
  /// column x (rtl/readout.h).
  unsigned adc_lanes = 1;
  StepMode mode = StepMode::Time;   ///< see analog_engine.h
  double clock_hz = 100e6;          ///< PCLK, hertz; the period is rounded to the 1 ps time resolution
  emulator::EmulatorParams analog;  ///< process, model (linear/mosfet), mismatch, ideal clamps...
  std::string vcd_path;             ///< empty: no trace ("x.vcd" or "x": SystemC writes x.vcd)
  std::vector<Index> traced_nodes;  ///< analog node voltages traced into the VCD (linear indices)
  /// With traced nodes: also bring the analog array up to date (and the traced voltages) every
  /// this many cycles, so waveforms are smooth in time-stepped mode; 0 = at events only.
  unsigned trace_every_cycles = 0;
  std::optional<std::uint64_t> noise_seed;  ///< kT/C noise at the sample-and-hold (none if empty)
  double comparator_offset_volt = 0.0;      ///< comp = V_held >= V_dac + offset
  bool record_samples = false;              ///< keep every sample instant (samples())
  unsigned max_wait_states = 100000;        ///< a transfer with more wait states is an Error
  HostBus host_bus = HostBus::Apb;          ///< EmulatedChip's path to the registers (TlmChip: always TLM)
};

class EmulatedChip : public rtl::BusInterface, public rtl::ChipIrq {
 public:
  /// Elaborates the chip and runs its reset (PRESETn low for 3 cycles, then one cycle). Throws
  /// InputError on an unsupported array size, ADC width, clock or emulator parameter, and
  /// hfgrid::Error when a chip was already constructed in this process.
  explicit EmulatedChip(const CosimConfig& config);
  ~EmulatedChip() override;
  EmulatedChip(const EmulatedChip&) = delete;
  EmulatedChip& operator=(const EmulatedChip&) = delete;

  /// One APB read transfer (setup, access, wait states while PREADY is low); PSLVERR gives
  /// BusStatus::SlaveError. Throws hfgrid::Error when PREADY stays low for max_wait_states.
  rtl::BusRead read(std::uint32_t addr) override;
  /// One APB write transfer.
  rtl::BusStatus write(std::uint32_t addr, std::uint32_t data) override;

  /// The interrupt line now.
  bool irq() const;
  /// Runs n idle clock cycles (PSEL low).
  void run_cycles(std::uint64_t n);
  /// Runs until irq is high (true; at once if it is high already) or max_cycles elapsed (false).
  bool wait_irq(std::uint64_t max_cycles);
  /// rtl::ChipIrq: the same as wait_irq.
  bool wait(std::uint64_t max_cycles) override { return wait_irq(max_cycles); }
  /// Rising PCLK edges since the reset release.
  std::uint64_t cycles() const;
  /// Simulation time, seconds.
  double sim_time_s() const;
  /// The PCLK period, seconds (1 / clock_hz rounded to 1 ps).
  double clock_period_s() const;
  /// Wait states of the last transfer.
  unsigned last_wait_states() const;
  /// The last read's or write's duration as its bus master saw it, seconds: (2 + wait states)
  /// PCLK periods on either host bus (over TLM: the time b_transport consumed plus the delay it
  /// returned).
  double last_transfer_s() const;
  /// APB transfers since construction.
  std::uint64_t transfers() const;

  /// The analog array now (volts, one per cell x + W y), for scoreboards. Brings the analog
  /// state up to the present time first (this does not change the results of either mode).
  std::vector<double> node_voltages() const;
  /// max over cells of |v - v_DC| now (volts): the array's distance from its settled state.
  double max_error_to_dc_volt() const;
  /// The emulator behind the analog core (brought up to the present time).
  const emulator::Emulator& analog() const;
  /// The analog core: present grid, DAC voltages, samples, configuration log, counters.
  const AnalogEngine& engine() const;

  /// The settling time of the present configuration as the emulator alone sees it: a fresh
  /// Emulator replays the configuration log (same grids, DAC voltages and change times) up to the
  /// last change, then runs run_until_settled(tol_volt). Returns the absolute time (seconds) from
  /// which max |v - v_DC| <= tol_volt; NaN when it does not settle before t_max_s.
  double standalone_settling_time_s(double tol_volt, double t_max_s) const;

  const CosimConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hfgrid::cosim
