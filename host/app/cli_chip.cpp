// The chip options of the CLI (cli_chip.h).
#include "cli_chip.h"

#include <string>

#include "hfgrid/core/error.h"
#include "hfgrid/rtl/built_chips.h"

namespace hfgrid::cli {

void add_chip_options(CLI::App& cmd, EmulatedChipOptions& o, bool vcd) {
  cmd.add_option("--array", o.array, "Chip array size N (N x N cells): " + rtl::built_arrays_text())
      ->capture_default_str();
  cmd.add_option("--adc-bits", o.adc_bits, "ADC resolution: 8, 10 or 12")->capture_default_str();
  cmd.add_option("--adcs", o.adcs,
                 "SAR converters working in parallel (K, dividing N; converter x mod K reads column x)")
      ->capture_default_str();
  cmd.add_option("--mode", o.mode, "Analog core stepping: time|cycle")->capture_default_str();
  cmd.add_option("--clock-hz", o.clock_hz, "PCLK frequency, hertz")->capture_default_str();
  cmd.add_option("--model", o.model, "Channel model: linear|mosfet")->capture_default_str();
  cmd.add_option("--process", o.process, "Process preset: 2um|65nm")->capture_default_str();
  cmd.add_option("--mismatch-seed", o.mismatch_seed, "Pelgrom V_t mismatch of every transistor, seeded");
  cmd.add_option("--noise-seed", o.noise_seed,
                 "kT/C noise at the sample-and-hold of every conversion, seeded (default: none)");
  cmd.add_flag("--ideal-clamps", o.ideal_clamps, "Clamp nodes ideally (no switch resistance)");
  cmd.add_option("--clamp-topology", o.clamp_topology,
                 "Channels at a clamped cell end at its supply rail (rail) or its node (node)")
      ->capture_default_str();
  cmd.add_option("--gate-code", o.gate_code, "GATE_DAC code the driver programs (1..255)")
      ->capture_default_str();
  cmd.add_option(
      "--settle-cycles", o.settle_cycles,
      "Settle length in clock cycles (default: the driver's bound from the map and the RC constant)");
  cmd.add_option("--settle-margin", o.settle_margin, "Multiply the driver's settle bound by this (>= 1)")
      ->capture_default_str();
  cmd.add_option("--plateau-search", o.plateau_search_cells,
                 "Cells a search may cross where 1 - phi is below one LSB (top code) before the query fails")
      ->capture_default_str();
  cmd.add_option(
         "--host-bus", o.host_bus,
         "How the driver reaches the registers: apb (pin-level APB) or tlm (the TLM-2.0 target socket)")
      ->capture_default_str();
  if (vcd) cmd.add_option("--vcd", o.vcd, "Write a VCD of the run (digital signals and traced analog nodes)");
}

void reject_chip_options(const CLI::App& cmd, std::initializer_list<const char*> extra) {
  static constexpr const char* kChipOptions[] = {
      "--array",         "--adc-bits",      "--adcs",           "--mode",
      "--clock-hz",      "--model",         "--process",        "--mismatch-seed",
      "--noise-seed",    "--ideal-clamps",  "--clamp-topology", "--gate-code",
      "--settle-cycles", "--settle-margin", "--plateau-search", "--host-bus"};
  for (const char* opt : kChipOptions)
    if (cmd.count(opt)) throw InputError(std::string(opt) + ": goes with --backend chip");
  for (const char* opt : extra)
    if (cmd.count(opt)) throw InputError(std::string(opt) + ": goes with --backend chip");
}

}  // namespace hfgrid::cli
