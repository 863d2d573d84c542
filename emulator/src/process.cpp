// Process presets and parameter checks. Sources of the preset values: docs/analog-model.md.
#include "hfgrid/emulator/process.h"

#include <cmath>
#include <sstream>

#include "hfgrid/core/error.h"

namespace hfgrid::emulator {

namespace {

constexpr double kBoltzmannJoulePerKelvin = 1.380649e-23;     // CODATA 2018 (exact)
constexpr double kElementaryChargeCoulomb = 1.602176634e-19;  // CODATA 2018 (exact)

std::string fmt(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

void require_finite(double v, const char* field) {
  if (!std::isfinite(v)) throw InputError(std::string(field) + ": must be a finite number, got " + fmt(v));
}
void require_positive(double v, const char* field) {
  require_finite(v, field);
  if (v <= 0.0) throw InputError(std::string(field) + ": must be > 0, got " + fmt(v));
}
void require_nonnegative(double v, const char* field) {
  require_finite(v, field);
  if (v < 0.0) throw InputError(std::string(field) + ": must be >= 0, got " + fmt(v));
}

}  // namespace

ChannelModel parse_channel_model(const std::string& text, const std::string& what) {
  if (text == "linear") return ChannelModel::Linear;
  if (text == "mosfet") return ChannelModel::Mosfet;
  throw InputError(what + ": unknown channel model '" + text + "' (expected linear|mosfet)");
}

const char* to_string(ChannelModel model) { return model == ChannelModel::Linear ? "linear" : "mosfet"; }

ClampTopology parse_clamp_topology(const std::string& text, const std::string& what) {
  if (text == "rail") return ClampTopology::Rail;
  if (text == "node") return ClampTopology::Node;
  throw InputError(what + ": unknown clamp topology '" + text + "' (expected rail|node)");
}

const char* to_string(ClampTopology topology) { return topology == ClampTopology::Rail ? "rail" : "node"; }

std::vector<std::string> process_preset_names() { return {"2um", "65nm"}; }

bool design_rule_ok(const EmulatorParams& params) {
  return params.ideal_clamps || params.clamp_topology == ClampTopology::Rail;
}

std::string design_rule_warning(const EmulatorParams& params) {
  if (design_rule_ok(params)) return {};
  return "warning: --clamp-topology node with finite clamp switches: an obstacle cell's node conducts "
         "between its free neighbours, so the settled array can have local minima other than the "
         "goals (docs/analog-model.md, \"Clamp topology\"); --clamp-topology rail keeps them out";
}

ProcessParams process_preset(const std::string& name, const std::string& what) {
  ProcessParams p;  // the defaults are the 2um preset
  if (name == "2um") return p;
  if (name == "65nm") {
    p.name = "65nm";
    p.c_node_farad = 3e-15;
    p.r_on_ohm = 3e3;
    p.r_switch_ohm = 500.0;
    p.g_off_siemens = 5e-9;
    p.v_high_volt = 0.5;
    p.v_gate_volt = 1.2;
    p.vt0_volt = 0.35;
    p.kp_amp_per_volt2 = 300e-6;
    p.l_um = 0.12;
    p.lambda_per_volt = 0.3;
    p.gamma_sqrt_volt = 0.3;
    p.phi_volt = 0.8;
    p.a_vt_volt_um = 3e-3;
    return p;
  }
  throw InputError(what + ": unknown process '" + name + "' (expected 2um|65nm)");
}

double thermal_voltage(const ProcessParams& p) {
  return kBoltzmannJoulePerKelvin * p.temperature_kelvin / kElementaryChargeCoulomb;
}

double threshold_volt(const ProcessParams& p, bool body_effect, double vsb_volt) {
  if (!body_effect || p.gamma_sqrt_volt == 0.0) return p.vt0_volt;
  // ngspice mos1load.c: sarg = sqrt(PHI - Vbs) for Vbs <= 0, else its tangent sqrt(PHI) - Vbs /
  // (2 sqrt(PHI)), floored at 0; Vt = VTO + GAMMA (sarg - sqrt(PHI)).
  const double vbs = -vsb_volt;
  const double sphi = std::sqrt(p.phi_volt);
  double sarg = vbs <= 0.0 ? std::sqrt(p.phi_volt - vbs) : sphi - vbs / (2.0 * sphi);
  if (sarg < 0.0) sarg = 0.0;
  return p.vt0_volt + p.gamma_sqrt_volt * (sarg - sphi);
}

double mid_overdrive_volt(const ProcessParams& p, bool body_effect, double v_gate_volt) {
  const double vs = 0.5 * p.v_high_volt;
  return v_gate_volt - vs - threshold_volt(p, body_effect, vs);
}

double channel_w_um(const ProcessParams& p, bool body_effect) {
  return p.l_um / (p.kp_amp_per_volt2 * p.r_on_ohm * mid_overdrive_volt(p, body_effect, p.v_gate_volt));
}

void validate(const EmulatorParams& e) {
  const ProcessParams& p = e.process;
  require_positive(p.c_node_farad, "c_node_farad (--c-node)");
  require_positive(p.r_on_ohm, "r_on_ohm (--r-on)");
  require_positive(p.r_switch_ohm, "r_switch_ohm (--r-switch)");
  require_nonnegative(p.g_off_siemens, "g_off_siemens (--g-off)");
  require_nonnegative(p.v_high_volt, "v_high_volt (--v-high)");
  require_finite(p.v_gate_volt, "v_gate_volt (--v-gate)");
  require_finite(p.vt0_volt, "vt0_volt (--vt0)");
  require_positive(p.kp_amp_per_volt2, "kp_amp_per_volt2 (--kp)");
  require_positive(p.l_um, "l_um (--l-um)");
  require_nonnegative(p.lambda_per_volt, "lambda_per_volt (--lambda)");
  require_nonnegative(p.gamma_sqrt_volt, "gamma_sqrt_volt (--gamma)");
  require_positive(p.phi_volt, "phi_volt (--phi)");
  require_nonnegative(p.a_vt_volt_um, "a_vt_volt_um (--a-vt)");
  require_positive(p.temperature_kelvin, "temperature_kelvin (--temperature)");
  require_nonnegative(p.gmin_siemens, "gmin_siemens (--gmin)");
  require_finite(e.init_volt, "init_volt (--init)");
  require_positive(e.rtol, "rtol (--rtol)");
  require_positive(e.atol_volt, "atol_volt (--atol)");
  if (e.rtol >= 1.0) throw InputError("rtol (--rtol): must be < 1, got " + fmt(e.rtol));
  if (e.krylov_min_nodes < 1) throw InputError("krylov_min_nodes: must be >= 1");
  if (e.threads < 0) throw InputError("threads: must be >= 0 (0 = automatic)");
  // Every channel sees a source voltage in [0, V_high]; it conducts only where
  // V_gate - V_s > Vt(V_s). With V_gate at or below Vt(0) = VTO no channel ever conducts.
  if (p.v_gate_volt <= p.vt0_volt)
    throw InputError("v_gate_volt (--v-gate): " + fmt(p.v_gate_volt) +
                     " V is at or below the threshold voltage VTO = " + fmt(p.vt0_volt) +
                     " V: every channel is off");
  const double vov = mid_overdrive_volt(p, e.body_effect, p.v_gate_volt);
  if (vov <= 0.0)
    throw InputError(
        "v_gate_volt (--v-gate): " + fmt(p.v_gate_volt) +
        " V leaves no overdrive at V_s = V_high/2 = " + fmt(0.5 * p.v_high_volt) + " V (Vt there is " +
        fmt(threshold_volt(p, e.body_effect, 0.5 * p.v_high_volt)) +
        " V): the channels are off over half the signal range; raise --v-gate or lower --v-high");
}

EmulatorParams::LinearSolver parse_linear_solver(const std::string& text, const std::string& what) {
  using LS = EmulatorParams::LinearSolver;
  if (text == "auto") return LS::Auto;
  if (text == "klu") return LS::Klu;
  if (text == "krylov") return LS::Krylov;
  throw InputError(what + ": unknown '" + text + "' (expected auto|klu|krylov)");
}

const char* to_string(EmulatorParams::LinearSolver solver) {
  switch (solver) {
    case EmulatorParams::LinearSolver::Auto: return "auto";
    case EmulatorParams::LinearSolver::Klu: return "klu";
    case EmulatorParams::LinearSolver::Krylov: return "krylov";
  }
  return "?";
}

}  // namespace hfgrid::emulator
