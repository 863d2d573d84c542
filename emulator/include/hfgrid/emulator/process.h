// Process parameters of the analog resistive grid and the presets "2um" and "65nm".
//
// Every quantity carries its unit in its name. docs/analog-model.md gives the sources of every
// preset value; each value can be overridden field by field (the CLI sets them by name).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace hfgrid::emulator {

/// The channel model of the transistors between neighbouring nodes.
enum class ChannelModel {
  Linear,  ///< a linear resistor: the MOSFET's small-signal conductance at Vds = 0, Vs = V_high/2
  Mosfet,  ///< MOSFET level 1 (Shichman & Hodges 1968), source and drain at the node voltages
};

ChannelModel parse_channel_model(const std::string& text, const std::string& what = "--model");
const char* to_string(ChannelModel model);

/// How a channel that ends at a clamped cell (obstacle, source, goal) is connected there
/// (docs/analog-model.md, "Clamp topology").
enum class ClampTopology {
  /// To the clamped cell's node, which its clamp switch holds near the supply: with finite
  /// switches that node conducts between its free neighbours, and the settled array can have
  /// local minima other than the goals.
  Node,
  /// To the cell's supply rail, through a selector at the channel's end (V_high for an obstacle
  /// or source, ground for a goal): every free node is a positive-weighted mean of its free
  /// neighbours and the rails, so its only minima are next to goals. The selectors are ideal
  /// switches in the model.
  Rail,
};

ClampTopology parse_clamp_topology(const std::string& text, const std::string& what = "--clamp-topology");
const char* to_string(ClampTopology topology);

/// One process: device, node and supply parameters (SI units, lengths in micrometres).
struct ProcessParams {
  std::string name = "2um";
  double c_node_farad = 50e-15;       ///< parasitic capacitance of a node to ground
  double r_on_ohm = 10e3;             ///< channel resistance at Vds = 0, Vs = V_high / 2, V_gate
  double r_switch_ohm = 2e3;          ///< on-resistance of a clamp switch (finite clamps)
  double g_off_siemens = 10e-12;      ///< small-signal conductance of an off channel (leakage)
  double v_high_volt = 1.0;           ///< clamp voltage of obstacles, sources and the ring
  double v_gate_volt = 5.0;           ///< gate voltage of an on channel
  double vt0_volt = 0.8;              ///< zero-bias threshold voltage VTO
  double kp_amp_per_volt2 = 50e-6;    ///< transconductance parameter KP = mu_n C_ox
  double l_um = 6.0;                  ///< channel length L (W follows from r_on_ohm, see channel_w_um)
  double lambda_per_volt = 0.02;      ///< channel-length modulation LAMBDA
  double gamma_sqrt_volt = 0.5;       ///< body-effect coefficient GAMMA
  double phi_volt = 0.6;              ///< surface potential PHI = 2 phi_F
  double a_vt_volt_um = 30e-3;        ///< Pelgrom coefficient A_VT: sigma(dVt) = A_VT / sqrt(W L)
  double temperature_kelvin = 300.0;  ///< for kT/C noise and the thermal voltage of leakage
  double gmin_siemens = 1e-12;        ///< junction leakage per MOSFET terminal to bulk (SPICE GMIN)
};

/// The named presets: "2um" (a 1990s 2 um CMOS process, the era of Tarassenko & Blake 1990) and
/// "65nm". Throws InputError naming `what` for an unknown name.
ProcessParams process_preset(const std::string& name, const std::string& what = "--process");
std::vector<std::string> process_preset_names();

/// Everything that defines an emulated array besides its grid.
struct EmulatorParams {
  ProcessParams process;
  ChannelModel model = ChannelModel::Linear;
  bool ideal_clamps = false;  ///< clamp nodes ideally (eliminated) instead of through switches
  /// Rail by default: the design rule of docs/analog-model.md ("Clamp topology") that keeps the
  /// settled free cells free of spurious minima; Node is the naive cell, kept for comparison.
  ClampTopology clamp_topology = ClampTopology::Rail;
  bool body_effect = true;                     ///< MOSFET threshold depends on the source-bulk voltage
  bool leakage = false;                        ///< off channels conduct (subthreshold leakage, g_off)
  std::optional<std::uint64_t> mismatch_seed;  ///< Pelgrom mismatch of every transistor's Vt
  double init_volt = 0.0;                      ///< initial voltage of every unclamped node
  double rtol = 1e-5;                          ///< CVODE relative tolerance
  double atol_volt = 1e-6;  ///< CVODE absolute tolerance, volts (1/1000 of the 1 mV settling tolerance)
  enum class LinearSolver { Auto, Klu, Krylov } linear_solver = LinearSolver::Auto;
  /// Auto picks the Krylov path from this many state nodes on (docs/analog-model.md: as fast as
  /// KLU at 16^2, 1.7x faster at 32^2, 3.5x at 64^2, 5.6x at 100^2), and the DC point by multigrid
  /// from min(this, 4096) on.
  long krylov_min_nodes = 1024;
  /// OpenMP threads of the Krylov path (kernels and vectors); 0 = automatic: OpenMP's default
  /// from 2^18 state nodes on when a core is free (load average <= processors - 1), else one.
  int threads = 0;
};

/// Whether the settled array can have no local minimum other than a goal (docs/analog-model.md,
/// "Clamp topology"): true for the rail topology and for ideal clamps, false for the node
/// topology with finite clamp switches.
bool design_rule_ok(const EmulatorParams& params);
/// The stderr warning for a configuration that breaks the design rule.
std::string design_rule_warning(const EmulatorParams& params);

/// Throws InputError naming the offending field (e.g. "c_node_farad (--c-node)") for negative or
/// zero capacitances and resistances, NaN or infinite values, and a gate voltage below the
/// threshold of every channel.
void validate(const EmulatorParams& params);

/// Thermal voltage U_T = k T / q, volts.
double thermal_voltage(const ProcessParams& p);

/// Threshold voltage with body effect at source-bulk voltage vsb (ngspice MOS1 level 1:
/// VTO + GAMMA (sqrt(PHI + Vsb) - sqrt(PHI)), linearised for forward bias as ngspice does).
double threshold_volt(const ProcessParams& p, bool body_effect, double vsb_volt);

/// The gate overdrive V_gate - V_s - Vt(V_s) at the linearisation point V_s = V_high / 2.
double mid_overdrive_volt(const ProcessParams& p, bool body_effect, double v_gate_volt);

/// The channel width that gives r_on_ohm at the linearisation point: the level-1 small-signal
/// conductance at Vds = 0 is KP (W/L) V_ov (Shichman & Hodges 1968), so W = L / (KP R_on V_ov).
double channel_w_um(const ProcessParams& p, bool body_effect);

/// "auto" | "klu" | "krylov"; InputError "WHAT: unknown 'TEXT' (expected auto|klu|krylov)".
EmulatorParams::LinearSolver parse_linear_solver(const std::string& text,
                                                 const std::string& what = "--solver");
const char* to_string(EmulatorParams::LinearSolver solver);

}  // namespace hfgrid::emulator
