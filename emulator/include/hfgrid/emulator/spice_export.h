// SPICE export: the emulator's network as an ngspice netlist, and a reader for ngspice's ASCII
// raw files, so ngspice can serve as the test oracle on exactly the same circuit.
//
// Netlist: node n<cell> per state node (cell = the linear cell index of grid.h), the supplies
// vh (V_high) and vg (V_gate), ground 0. A capacitor to ground per node with IC = its initial
// voltage; a resistor (linear model) or a level-1 NMOS with bulk at ground (MOSFET model, one
// .model card per transistor when mismatch is on) per on channel; off channels with leakage as
// a resistor 1/g_off (linear) or a behavioural current source B (MOSFET, the subthreshold form
// of network.cpp); finite clamps as resistors r_switch to their supply; ideally clamped cells
// are the supply nets themselves. `.tran ... uic` and `.op`.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "hfgrid/emulator/network.h"

namespace hfgrid::emulator {

struct SpiceOptions {
  double t_stop_s = 0.0;      ///< .tran stop time (0: no .tran)
  double t_step_s = 0.0;      ///< .tran print step (0: t_stop / 1000)
  double t_max_step_s = 0.0;  ///< .tran maximum internal step (0: t_step)
  bool op = true;             ///< add .op
  double reltol = 1e-6;       ///< .options reltol (ngspice default 1e-3 is too loose for 1 mV)
  double vntol_volt = 1e-9;   ///< .options vntol
  double abstol_amp = 1e-15;  ///< .options abstol
  bool binary_raw = false;    ///< .options filetype=binary (8 bytes a value) instead of ascii
  std::string title = "hfgrid emulator network";
};

/// Writes the netlist with the per-cell initial voltages `v0_cells` (volts; size = cells).
void write_spice_netlist(std::ostream& os, const Network& net, const std::vector<double>& v0_cells,
                         const SpiceOptions& opts);
void write_spice_netlist(const std::string& path, const Network& net, const std::vector<double>& v0_cells,
                         const SpiceOptions& opts);

/// The SPICE node name of a cell: "n<cell>", or the supply net of an ideally clamped cell.
std::string spice_node(const Network& net, Index cell);

/// One plot of an ngspice raw file (`ngspice -b -r FILE`, `.options filetype=ascii` or binary).
struct SpicePlot {
  std::string name;                         ///< "Transient Analysis", "Operating Point"
  std::vector<std::string> variables;       ///< e.g. "time", "v(n12)"
  std::vector<std::vector<double>> points;  ///< points[k][variable]
  /// Index of a variable by name (case-insensitive), -1 if absent.
  int find(const std::string& var) const;
};

/// Reads every plot of an ASCII or binary raw file. Throws InputError naming the file and line.
std::vector<SpicePlot> read_spice_raw(const std::string& path);

}  // namespace hfgrid::emulator
