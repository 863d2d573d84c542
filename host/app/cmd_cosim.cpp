// hfgrid cosim: one program-settle-readout run of the emulated chip (rtl + analog core in one
// SystemC simulation) through the host driver, scored against the digital reference solution
// quantised to the ADC. Also the chip session shared with `plan --backend chip` (chip_session.h).
// docs/chip-driver.md.
#include <chrono>
#include <cmath>
#include <limits>

#include "chip_session.h"
#include "cli_common.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/field.h"
#include "hfgrid/cosim/dac_mapping.h"
#include "hfgrid/cosim/emulated_chip.h"
#include "hfgrid/emulator/process.h"
#include "hfgrid/host/chip_map.h"
#include "hfgrid/rtl/register_map.h"

namespace hfgrid::cli {

namespace {

class CosimIrq : public ChipIrq {
 public:
  explicit CosimIrq(cosim::EmulatedChip& c) : chip_(c) {}
  bool wait(std::uint64_t max_cycles) override { return chip_.wait_irq(max_cycles); }

 private:
  cosim::EmulatedChip& chip_;
};

emulator::EmulatorParams analog_params(const ChipOptions& o) {
  emulator::EmulatorParams p;
  p.process = emulator::process_preset(o.process, "--process");
  p.model = emulator::parse_channel_model(o.model, "--model");
  p.mismatch_seed = o.mismatch_seed;
  p.ideal_clamps = o.ideal_clamps;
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
ChipAnalogSpec chip_spec(const emulator::EmulatorParams& p, unsigned code, double clock_hz) {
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
  s.clock_hz = clock_hz;
  return s;
}

}  // namespace

void add_chip_options(CLI::App& cmd, ChipOptions& o, bool vcd) {
  cmd.add_option("--array", o.array, "Chip array size N (N x N cells): 16 or 64")->capture_default_str();
  cmd.add_option("--adc-bits", o.adc_bits, "ADC resolution: 8, 10 or 12")->capture_default_str();
  cmd.add_option("--mode", o.mode, "Analog core stepping: time|cycle")->capture_default_str();
  cmd.add_option("--clock-hz", o.clock_hz, "PCLK frequency, hertz")->capture_default_str();
  cmd.add_option("--model", o.model, "Channel model: linear|mosfet")->capture_default_str();
  cmd.add_option("--process", o.process, "Process preset: 2um|65nm")->capture_default_str();
  cmd.add_option("--mismatch-seed", o.mismatch_seed, "Pelgrom V_t mismatch of every transistor, seeded");
  cmd.add_flag("--ideal-clamps", o.ideal_clamps, "Clamp nodes ideally (no switch resistance)");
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
  if (vcd) cmd.add_option("--vcd", o.vcd, "Write a VCD of the run (digital signals and traced analog nodes)");
}

void reject_chip_options(const CLI::App& cmd, std::initializer_list<const char*> extra) {
  static constexpr const char* kChipOptions[] = {"--array",         "--adc-bits",      "--mode",
                                                 "--clock-hz",      "--model",         "--process",
                                                 "--mismatch-seed", "--ideal-clamps",  "--gate-code",
                                                 "--settle-cycles", "--settle-margin", "--plateau-search"};
  for (const char* opt : kChipOptions)
    if (cmd.count(opt)) throw InputError(std::string(opt) + ": goes with --backend chip");
  for (const char* opt : extra)
    if (cmd.count(opt)) throw InputError(std::string(opt) + ": goes with --backend chip");
}

ChipSession::ChipSession(const ChipOptions& o) {
  if (o.array != 16 && o.array != 64)
    throw InputError("--array: " + std::to_string(o.array) + " is not built (16 or 64)");
  if (o.adc_bits != 8 && o.adc_bits != 10 && o.adc_bits != 12)
    throw InputError("--adc-bits: " + std::to_string(o.adc_bits) + " is not built (8, 10 or 12)");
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
  cfg.mode = cosim::parse_step_mode(o.mode, "--mode");
  cfg.clock_hz = o.clock_hz;
  cfg.analog = analog_params(o);
  cfg.vcd_path = o.vcd;
  cfg.traced_nodes = o.traced_nodes;
  cfg.noise_seed = o.noise_seed;
  spec_ = chip_spec(cfg.analog, o.gate_code, o.clock_hz);
  chip_ = std::make_unique<cosim::EmulatedChip>(cfg);
  irq_ = std::make_unique<CosimIrq>(*chip_);
  driver_ = std::make_unique<ChipDriver>(*chip_, irq_.get());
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

namespace {

struct CosimOptions {
  MapOptions map;
  ChipOptions chip;
  std::vector<std::string> goals, traces;
  std::string bc = "dirichlet";
  double k = 0.5;
  Index scale = 1;
  bool json = false;
};

// The digital reference of one settle: the same array image (map, goals, padding) solved by
// CHOLMOD with ideal clamps, phi per array cell.
std::vector<double> reference_phi(const std::vector<CellKind>& cells, unsigned w, unsigned h) {
  Grid g(GridShape({Index{w}, Index{h}}));
  g.cells() = cells;
  return compute_field(g, BoundaryMix::Given, 1.0, Method::Cholmod).field.phi_values();
}

int run_cosim(const CosimOptions& o, const CLI::App& cmd) {
  const auto t0 = std::chrono::steady_clock::now();
  const BoundaryMix mix = parse_boundary_mix(o.bc);
  if (mix == BoundaryMix::Given) throw InputError("--bc: dirichlet, neumann or mixed");
  if (cmd.count("--k") && mix != BoundaryMix::Mixed) throw InputError("--k: applies to --bc mixed only");
  if (!(o.k >= 0.0 && o.k <= 1.0)) throw InputError("--k: must lie in [0, 1], got " + std::to_string(o.k));
  if (cmd.count("--settle-cycles") && o.chip.settle_cycles == 0)
    throw InputError("--settle-cycles: must be at least 1 (0 would never settle)");
  if (o.goals.empty()) throw InputError("--goal: at least one goal is required");
  Grid map = load_grid(o.map);
  if (o.scale != 1) map = downscale_blocked_any(map, o.scale);
  check_fits_array(map, o.chip.array, o.chip.array, "--map " + o.map.path);
  std::vector<Coord> goals;
  for (const auto& g : o.goals) {
    Coord c = parse_coord(g, "--goal");
    if (c.size() != 2) throw InputError("--goal " + g + ": the chip's maps are 2-D (X,Y)");
    goals.push_back(downscale_coord(c, o.scale));
  }
  std::vector<std::string> warnings;
  place_goals(map, goals, warnings);
  for (const auto& w : warnings) note("warning: " + w);
  ChipOptions co = o.chip;
  for (const auto& t : o.traces) {
    const Coord c = downscale_coord(parse_coord(t, "--trace"), o.scale);
    if (c.size() != 2 || !map.shape().contains(c)) throw InputError("--trace " + t + ": outside the map");
    co.traced_nodes.push_back(array_node(map, map.shape().index(c), co.array));
  }

  ChipSession s(co);
  ChipDriver& drv = s.driver();
  const ChipInfo& info = drv.info();
  note(info.to_string());
  const double full = std::ldexp(1.0, static_cast<int>(info.adc_bits));
  std::vector<CellKind> obstacles;
  if (mix != BoundaryMix::Neumann) obstacles.push_back(CellKind::DirichletObstacle);
  if (mix != BoundaryMix::Dirichlet) obstacles.push_back(CellKind::NeumannObstacle);

  nlohmann::json settles = nlohmann::json::array();
  double max_err = 0.0, max_code_err = 0.0, worst_margin = std::numeric_limits<double>::infinity();
  std::uint64_t settle_total = 0;
  std::vector<std::vector<std::uint32_t>> codes_per;
  std::vector<std::vector<double>> ref_per;
  const std::vector<Index> comp = free_components(map);
  std::vector<char> goal_comp(static_cast<std::size_t>(map.size()) + 1, 0);
  for (Index c = 0; c < map.size(); ++c)
    if (map[c] == CellKind::Goal) goal_comp[static_cast<std::size_t>(comp[static_cast<std::size_t>(c)])] = 1;
  for (CellKind obs : obstacles) {
    Grid g = map;
    g.set_obstacle_kind(obs);
    const std::vector<CellKind> cells = place_on_array(g, info.width, info.height);
    const SettleBound b = settle_bound(cells, info.width, info.height, s.spec(), info.adc_bits);
    const std::uint64_t cycles =
        co.settle_cycles
            ? co.settle_cycles
            : static_cast<std::uint64_t>(std::ceil(static_cast<double>(b.cycles) * co.settle_margin));
    drv.program(cells);
    drv.settle(cycles);
    const double t_irq_s = s.chip().sim_time_s();
    settle_total += cycles;
    const auto mw = static_cast<unsigned>(map.shape().extent(0)),
               mh = static_cast<unsigned>(map.shape().extent(1));
    const std::vector<std::uint32_t> codes = drv.burst(0, 0, mw - 1, mh - 1);
    // the emulator on its own: when is the array within half an LSB of its DC state?
    const double lsb_v = s.v_high_volt() / full;
    const double t_alone_s = s.chip().standalone_settling_time_s(0.5 * lsb_v, t_irq_s + 1e-3);
    const std::vector<double> phi = reference_phi(cells, info.width, info.height);
    double err = 0.0, code_err = 0.0;
    for (Index c = 0; c < map.size(); ++c) {
      if (is_blocked(map[c]) || !goal_comp[static_cast<std::size_t>(comp[static_cast<std::size_t>(c)])])
        continue;
      const double p = phi[static_cast<std::size_t>(array_node(map, c, info.width))];
      const auto code = static_cast<double>(codes[static_cast<std::size_t>(c)]);
      err = std::max(err, std::abs(code + 0.5 - full * p));
      const double ideal = std::min(full - 1.0, std::floor(full * p));
      code_err = std::max(code_err, std::abs(code - ideal));
    }
    max_err = std::max(max_err, err);
    max_code_err = std::max(max_code_err, code_err);
    // times from the last configuration change (the last CELL_DATA write): the array settles from
    // there, the driver's settle ends with the interrupt
    const double t_settle_start_s = s.chip().engine().config_log().back().t_s;
    const double margin = std::isnan(t_alone_s)
                              ? std::numeric_limits<double>::quiet_NaN()
                              : (t_irq_s - t_settle_start_s) / std::max(t_alone_s - t_settle_start_s, 1e-18);
    if (!std::isnan(margin)) worst_margin = std::min(worst_margin, margin);
    note(std::string(cell_kind_name(obs)) + " settle: " + std::to_string(cycles) + " cycles (bound " +
         std::to_string(b.cycles) + ", tau " + std::to_string(b.tau_s * 1e9) + " ns, lambda_min " +
         std::to_string(b.lambda_min) + "), emulator alone within 1/2 LSB after " +
         std::to_string((t_alone_s - t_settle_start_s) * 1e9) + " ns; max error " + std::to_string(err) +
         " LSB vs the digital reference");
    settles.push_back(
        {{"obstacle", cell_kind_name(obs)},
         {"settle_cycles", cycles},
         {"bound_cycles", b.cycles},
         {"tau_s", b.tau_s},
         {"lambda_min", b.lambda_min},
         {"lambda_rayleigh", b.lambda_ray},
         {"bound_iterations", b.iterations},
         {"nodes", b.nodes},
         {"floating_cells", b.floating},
         {"settle_s", (t_irq_s - t_settle_start_s)},             // last change -> interrupt
         {"emulator_half_lsb_s", t_alone_s - t_settle_start_s},  // last change -> within 1/2 LSB
         {"max_lsb_error_vs_reference", err},
         {"max_code_error_vs_reference", code_err}});
    codes_per.push_back(codes);
    ref_per.push_back(phi);
  }
  // the host's superposition k phi_D + (1 - k) phi_N (eq. 9) against the reference's
  double mixed_err = std::numeric_limits<double>::quiet_NaN();
  if (mix == BoundaryMix::Mixed) {
    mixed_err = 0.0;
    for (Index c = 0; c < map.size(); ++c) {
      if (is_blocked(map[c]) || !goal_comp[static_cast<std::size_t>(comp[static_cast<std::size_t>(c)])])
        continue;
      const auto a = static_cast<std::size_t>(array_node(map, c, info.width));
      const double chip_phi = (o.k * (codes_per[0][static_cast<std::size_t>(c)] + 0.5) +
                               (1.0 - o.k) * (codes_per[1][static_cast<std::size_t>(c)] + 0.5)) /
                              full;
      const double ref = o.k * ref_per[0][a] + (1.0 - o.k) * ref_per[1][a];
      mixed_err = std::max(mixed_err, full * std::abs(chip_phi - ref));
    }
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::json out = {{"cycles", s.chip().cycles()},
                        {"sim_time_s", s.chip().sim_time_s()},
                        {"settle_cycles", settle_total},
                        {"max_lsb_error_vs_reference", max_err},
                        {"max_code_error_vs_reference", max_code_err},
                        {"wall_s", wall_s},
                        {"array", info.width},
                        {"adc_bits", info.adc_bits},
                        {"bc", boundary_mix_name(mix)},
                        {"mode", co.mode},
                        {"model", co.model},
                        {"process", co.process},
                        {"transfers", drv.transfers()},
                        {"settle_vs_emulator_ratio",
                         std::isinf(worst_margin) ? nlohmann::json() : nlohmann::json(worst_margin)},
                        {"settles", settles}};
  if (mix == BoundaryMix::Mixed) {
    out["k"] = o.k;
    out["mixed_lsb_error_vs_reference"] = mixed_err;
  }
  note("cosim: " + std::to_string(s.chip().cycles()) + " cycles, " +
       std::to_string(s.chip().sim_time_s() * 1e6) + " us simulated, max error " + std::to_string(max_err) +
       " LSB vs the digital reference, " + std::to_string(wall_s) + " s wall");
  if (o.json) print_json(out);
  return kOk;
}

}  // namespace

void add_cosim_command(CLI::App& app, std::function<int()>& run) {
  auto o = std::make_shared<CosimOptions>();
  auto* cmd = app.add_subcommand("cosim",
                                 "Program, settle and read the emulated chip through the host driver; score "
                                 "against the digital solution");
  add_map_options(*cmd, o->map);
  cmd->add_option("--goal", o->goals, "Goal cell X,Y (repeatable)");
  cmd->add_option("--bc", o->bc, "Obstacle boundary condition: dirichlet|neumann|mixed (two settles)")
      ->capture_default_str();
  cmd->add_option("--k", o->k, "Mixing weight of eq. (9) for the mixed error report")->capture_default_str();
  cmd->add_option("--scale", o->scale,
                  "Downscale the map by F first (a coarse cell is blocked if any of its F x F is)")
      ->capture_default_str();
  cmd->add_option("--trace", o->traces, "Trace this cell's analog voltage into the VCD (X,Y, repeatable)");
  add_chip_options(*cmd, o->chip, true);
  cmd->add_flag("--json", o->json, "Print the result as JSON on stdout");
  cmd->callback([o, cmd, &run] { run = [o, cmd] { return run_cosim(*o, *cmd); }; });
}

}  // namespace hfgrid::cli
