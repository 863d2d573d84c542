// The emulated chip session (emulated_session.h): options, the chip's analog datasheet, the chip.
#include "hfgrid/chip/emulated_session.h"

#include <cmath>
#include <string>

#include "hfgrid/core/error.h"
#include "hfgrid/cosim/dac_mapping.h"
#include "hfgrid/cosim/emulated_chip.h"
#include "hfgrid/emulator/process.h"
#include "hfgrid/rtl/built_chips.h"
#include "hfgrid/rtl/register_map.h"

namespace hfgrid {

emulator::EmulatorParams emulated_analog_params(const EmulatedChipOptions& o) {
  emulator::EmulatorParams p;
  p.process = emulator::process_preset(o.process, "--process");
  p.model = emulator::parse_channel_model(o.model, "--model");
  p.mismatch_seed = o.mismatch_seed;
  p.ideal_clamps = o.ideal_clamps;
  p.clamp_topology = emulator::parse_clamp_topology(o.clamp_topology, "--clamp-topology");
  p.linear_solver = o.solver;
  emulator::validate(p);
  return p;
}

// The datasheet figures of the emulated chip at gate DAC code `code` (dac_mapping.h): the
// channel's worst-case on-resistance over the operating range, for the settle bound.
//  - Conductance of a channel: KP (W/L) V_ov (level 1 at V_ds = 0; Shichman & Hodges 1968), and the
//    gate DAC sets V_gate(code) = V_gate,0 + (V_gate,preset - V_gate,0) code / 255 with
//    V_ov(V_gate,0) = 0 at V_s = V_high / 2, so the nominal R(code) = R_on 255 / code.
//  - Mismatch: V_t shifted by up to 4 sigma, sigma = A_VT / sqrt(W L) (Pelgrom 1989): the
//    overdrive loses 4 sigma.
//  - MOSFET model: the smallest overdrive over the node range is at V_s = V_high (body effect
//    largest): V_gate - V_high - V_t(V_high). In the linear region the output conductance is
//    KP (W/L) (V_ov - V_ds) (ibid.); near the settled state V_ds between neighbours is small, so
//    the asymptotic rate follows V_ov. (An argument, not a bound: the MOSFET network is not linear;
//    the settle test checks it.)
// With these, R_worst = R_on V_ov,nominal / V_ov,worst (R_on at the preset's gate voltage).
ChipAnalogSpec emulated_chip_spec(const emulator::EmulatorParams& p, unsigned code, double clock_hz) {
  const emulator::ProcessParams& pp = p.process;
  const double vg = cosim::gate_dac_volt(p, code);
  const double vov_preset = emulator::mid_overdrive_volt(pp, p.body_effect, pp.v_gate_volt);
  double vov_worst = emulator::mid_overdrive_volt(pp, p.body_effect, vg);
  if (p.model == emulator::ChannelModel::Mosfet)
    vov_worst = vg - pp.v_high_volt - emulator::threshold_volt(pp, p.body_effect, pp.v_high_volt);
  if (p.mismatch_seed) {
    const double w_um = emulator::channel_w_um(pp, p.body_effect);
    vov_worst -= 4.0 * pp.a_vt_volt_um / std::sqrt(w_um * pp.l_um);
  }
  if (!(vov_worst > 0.0))
    throw InputError("--gate-code " + std::to_string(code) +
                     ": a channel may have no overdrive at the worst corner (V_ov = " +
                     std::to_string(vov_worst) + " V); use a larger code");
  ChipAnalogSpec s;
  s.r_on_ohm = pp.r_on_ohm * vov_preset / vov_worst;
  s.c_node_farad = pp.c_node_farad;
  s.r_switch_ohm = p.ideal_clamps ? 0.0 : pp.r_switch_ohm;
  s.rail_clamps = p.clamp_topology == emulator::ClampTopology::Rail;
  s.clock_hz = clock_hz;
  return s;
}

ChipSession::ChipSession(const EmulatedChipOptions& o) : options_(o) {
  if (!rtl::is_built_array(o.array))
    throw InputError("--array: " + std::to_string(o.array) + " is not built (" + rtl::built_arrays_text() +
                     ")");
  if (!rtl::is_built_adc_bits(o.adc_bits))
    throw InputError("--adc-bits: " + std::to_string(o.adc_bits) + " is not built (" +
                     rtl::built_adc_bits_text() + ")");
  if (!rtl::regmap::adc_lanes_valid(o.array, o.adcs))
    throw InputError("--adcs: " + std::to_string(o.adcs) + " converters for the " + std::to_string(o.array) +
                     "-cell-wide array (expected 1.." + std::to_string(rtl::regmap::kMaxAdcLanes) +
                     " dividing " + std::to_string(o.array) + ")");
  if (!(o.clock_hz > 0.0) || !std::isfinite(o.clock_hz))
    throw InputError("--clock-hz: must be a positive frequency, got " + std::to_string(o.clock_hz));
  if (o.gate_code < 1 || o.gate_code > 255)
    throw InputError("--gate-code: must lie in 1..255, got " + std::to_string(o.gate_code));
  if (o.settle_cycles >= (std::uint64_t{1} << 40))
    throw InputError("--settle-cycles: " + std::to_string(o.settle_cycles) + " is beyond any useful settle");
  if (!(o.settle_margin >= 1.0)) throw InputError("--settle-margin: must be >= 1");
  if (o.plateau_search_cells < 0) throw InputError("--plateau-search: must be >= 0");
  cosim::CosimConfig cfg;
  cfg.array = o.array;
  cfg.adc_bits = o.adc_bits;
  cfg.adc_lanes = o.adcs;
  cfg.mode = cosim::parse_step_mode(o.mode, "--mode");
  cfg.clock_hz = o.clock_hz;
  cfg.analog = emulated_analog_params(o);
  cfg.vcd_path = o.vcd;
  cfg.traced_nodes = o.traced_nodes;
  cfg.noise_seed = o.noise_seed;
  cfg.host_bus = cosim::parse_host_bus(o.host_bus, "--host-bus");
  analog_ = cfg.analog;
  spec_ = emulated_chip_spec(cfg.analog, o.gate_code, o.clock_hz);
  chip_ = std::make_unique<cosim::EmulatedChip>(cfg);
  // the emulated chip is its own irq line (rtl::ChipIrq)
  driver_ = std::make_unique<ChipDriver>(*chip_, chip_.get());
  driver_->set_gate_dac(o.gate_code);
  ChipFieldParams fp;
  fp.spec = spec_;
  fp.settle_cycles = o.settle_cycles;
  fp.settle_margin = o.settle_margin;
  fp.plateau_search_cells = o.plateau_search_cells;
  source_ = std::make_unique<ChipFieldSource>(*driver_, fp);
}

ChipSession::~ChipSession() = default;

double ChipSession::v_high_volt() const { return chip_->engine().v_high_volt(); }
std::uint64_t ChipSession::chip_cycles() const { return chip_->cycles(); }

}  // namespace hfgrid
