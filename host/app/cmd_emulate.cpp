// hfgrid emulate: the analog resistive-grid array as an RC network, integrated until settled.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>

#include "cli_common.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/field.h"
#include "hfgrid/core/npy.h"
#include "hfgrid/core/progress.h"
#include "hfgrid/core/stopwatch.h"
#include "hfgrid/emulator/emulator.h"
#include "hfgrid/emulator/spice_export.h"

namespace hfgrid::cli {

namespace {

struct EmulateOptions {
  MapOptions map;
  std::vector<std::string> goals;
  std::string bc = "dirichlet";
  std::string model = "linear";
  std::string process = "2um";
  std::string solver = "auto";
  std::string clamp_topology = emulator::to_string(emulator::EmulatorParams{}.clamp_topology);
  double r_on = 0, c_node = 0, v_high = 0, v_gate = 0, r_switch = 0, g_off = 0, vt0 = 0, kp = 0, l_um = 0,
         lambda = 0, gamma = 0, phi = 0, a_vt = 0, temperature = 0, gmin = 0;
  bool ideal_clamps = false, leakage = false, no_body = false;
  std::uint64_t mismatch = 0;
  double init = 0.0;
  double t_end = 0.0;
  bool until_settled = false;
  double t_max = 1.0;
  double settle_tol = 1e-3;
  double rtol = 1e-5, atol = 1e-6;
  std::uint64_t noise_seed = 0;
  std::string out, spice;
  bool json = false;
};

int run_emulate(const EmulateOptions& o, const CLI::App& cmd) {
  using namespace emulator;
  const auto wall0 = SteadyClock::now();
  const bool has_t_end = cmd.count("--t-end") > 0;
  if (has_t_end == o.until_settled)
    throw InputError("emulate: give exactly one of --t-end SECONDS and --until-settled");
  if (cmd.count("--t-max") && !o.until_settled) throw InputError("--t-max: applies to --until-settled only");
  if (has_t_end && !(o.t_end > 0.0 && std::isfinite(o.t_end)))
    throw InputError("--t-end: must be a time > 0 s");
  if (!(o.t_max > 0.0 && std::isfinite(o.t_max))) throw InputError("--t-max: must be a time > 0 s");

  EmulatorParams p;
  p.process = process_preset(o.process);
  p.model = parse_channel_model(o.model);
  // Every preset value can be overridden by name.
  auto over = [&](const char* opt, double v, double& field) {
    if (cmd.count(opt)) field = v;
  };
  over("--r-on", o.r_on, p.process.r_on_ohm);
  over("--c-node", o.c_node, p.process.c_node_farad);
  over("--v-high", o.v_high, p.process.v_high_volt);
  over("--v-gate", o.v_gate, p.process.v_gate_volt);
  over("--r-switch", o.r_switch, p.process.r_switch_ohm);
  over("--g-off", o.g_off, p.process.g_off_siemens);
  over("--vt0", o.vt0, p.process.vt0_volt);
  over("--kp", o.kp, p.process.kp_amp_per_volt2);
  over("--l-um", o.l_um, p.process.l_um);
  over("--lambda", o.lambda, p.process.lambda_per_volt);
  over("--gamma", o.gamma, p.process.gamma_sqrt_volt);
  over("--phi", o.phi, p.process.phi_volt);
  over("--a-vt", o.a_vt, p.process.a_vt_volt_um);
  over("--temperature", o.temperature, p.process.temperature_kelvin);
  over("--gmin", o.gmin, p.process.gmin_siemens);
  p.ideal_clamps = o.ideal_clamps;
  p.clamp_topology = parse_clamp_topology(o.clamp_topology, "--clamp-topology");
  p.leakage = o.leakage;
  p.body_effect = !o.no_body;
  if (cmd.count("--mismatch")) p.mismatch_seed = o.mismatch;
  p.init_volt = o.init;
  p.rtol = o.rtol;
  p.atol_volt = o.atol;
  p.linear_solver = parse_linear_solver(o.solver, "--solver");
  if (!(o.settle_tol > 0.0 && std::isfinite(o.settle_tol))) throw InputError("--settle-tol: must be > 0 V");
  validate(p);

  Grid grid = load_grid(o.map);
  if (o.bc == "dirichlet")
    grid.set_obstacle_kind(CellKind::DirichletObstacle);
  else if (o.bc == "neumann")
    grid.set_obstacle_kind(CellKind::NeumannObstacle);
  else if (o.bc != "given")
    throw InputError("--bc: unknown '" + o.bc + "' (expected dirichlet|neumann|given)");
  if (!o.goals.empty()) {
    std::vector<Coord> goals;
    for (const auto& g : o.goals) goals.push_back(parse_coord(g, "--goal"));
    std::vector<std::string> warnings;
    place_goals(grid, goals, warnings);
    for (const auto& w : warnings) note("warning: " + w);
  }

  if (!design_rule_ok(p)) note(design_rule_warning(p));
  Emulator emu(grid, p);
  const std::vector<double> v0 = emu.voltages();
  const double t_cap = has_t_end ? o.t_end : o.t_max;
  // On a terminal: progress as the error's decay on a log scale, from the first step's
  // max |v - v_DC| down to the tolerance (the settling of an RC network is exponential in time).
  std::function<void(double, double)> on_step;
  std::shared_ptr<ProgressLine> line;
  if (::isatty(STDERR_FILENO) != 0) {
    line = std::make_shared<ProgressLine>("emulate", 0,
                                          [](const std::string& t) { std::cerr << t << std::flush; });
    on_step = [line, tol = o.settle_tol, e0 = 0.0](double t_s, double err_volt) mutable {
      if (e0 <= 0.0) e0 = std::max(err_volt, tol * (1.0 + 1e-9));
      const double f = err_volt <= tol ? 1.0 : std::log(e0 / err_volt) / std::log(e0 / tol);
      char detail[96];
      std::snprintf(detail, sizeof detail, "t = %.3g s, max |v - v_DC| = %.3g V", t_s, err_volt);
      line->update_fraction(f, false, detail);
    };
  }
  SettleResult r = emu.run_until_settled(o.settle_tol, t_cap, on_step);
  if (line) line->update_fraction(1.0, true, r.settled ? "settled" : "not settled");
  if (has_t_end && emu.time_s() < o.t_end) emu.advance_to(o.t_end);
  const EmulatorStats st = emu.stats();
  const double wall_s = seconds_since(wall0);

  note(std::string("emulate: ") + to_string(p.model) + " model, process " + p.process.name + ", " +
       std::to_string(emu.network().states()) + " state nodes, " + emu.linear_solver_name() + ", " +
       (r.settled ? "settled to " + std::to_string(o.settle_tol) +
                        " V at t = " + std::to_string(r.settling_time_s) + " s"
                  : "not settled by t = " + std::to_string(r.t_end_s) + " s (max |v - v_DC| " +
                        std::to_string(r.max_error_volt) + " V)") +
       ", " + std::to_string(st.steps) + " steps, " + std::to_string(wall_s) + " s wall");

  if (!o.out.empty()) {
    std::vector<double> v = cmd.count("--noise") ? emu.sample(o.noise_seed) : emu.voltages();
    write_npy_field(o.out, grid.shape(), v);
  }
  if (!o.spice.empty()) {
    SpiceOptions so;
    so.t_stop_s = emu.time_s();
    so.title = "hfgrid emulate --map " + o.map.path;
    write_spice_netlist(o.spice, emu.network(), v0, so);
  }
  if (o.json) {
    print_json({{"settled", r.settled},
                {"settling_time_s", r.settled ? r.settling_time_s : r.t_end_s},
                {"t_end_s", emu.time_s()},
                {"steps", st.steps},
                {"wall_s", wall_s},
                {"nodes", grid.size()},
                {"state_nodes", emu.network().states()},
                {"max_error_v", r.max_error_volt},
                {"model", to_string(p.model)},
                {"process", p.process.name},
                {"clamp_topology", to_string(p.clamp_topology)},
                {"design_rule_ok", design_rule_ok(p)},
                {"linear_solver", emu.linear_solver_name()},
                {"dc_s", st.dc_s},
                {"rhs_evals", st.rhs_evals},
                {"jac_evals", st.jac_evals},
                {"lin_setups", st.lin_setups},
                {"lin_iters", st.lin_iters}});
  }
  if (o.until_settled && !r.settled) return kFailed;
  return kOk;
}

}  // namespace

void add_emulate_command(CLI::App& app, std::function<int()>& run) {
  auto o = std::make_shared<EmulateOptions>();
  auto* cmd = app.add_subcommand(
      "emulate", "Emulate the analog resistive-grid array (RC network, SUNDIALS) until it settles");
  add_map_options(*cmd, o->map);
  cmd->add_option("--goal", o->goals,
                  "Goal cell X,Y[,Z...] (repeatable; optional: the ring is always a clamp)");
  cmd->add_option("--bc", o->bc, "Obstacle boundary: dirichlet|neumann|given (given: as the .npy codes say)")
      ->capture_default_str();
  cmd->add_option("--model", o->model, "Channel model: linear|mosfet")->capture_default_str();
  cmd->add_option("--process", o->process, "Process preset: 2um|65nm (see docs/analog-model.md)")
      ->capture_default_str();
  cmd->add_option("--r-on", o->r_on, "Channel on-resistance at V_s = V_high/2, ohm (sizes the MOSFET's W)");
  cmd->add_option("--c-node", o->c_node, "Node capacitance to ground, farad");
  cmd->add_option("--v-high", o->v_high, "Clamp voltage of obstacles, sources and the ring, volt");
  cmd->add_option("--v-gate", o->v_gate, "Gate voltage of the on channels, volt");
  cmd->add_option("--r-switch", o->r_switch, "Clamp switch on-resistance, ohm (without --ideal-clamps)");
  cmd->add_option("--g-off", o->g_off, "Off-channel leakage conductance, siemens (with --leakage)");
  cmd->add_option("--vt0", o->vt0, "MOSFET zero-bias threshold VTO, volt");
  cmd->add_option("--kp", o->kp, "MOSFET transconductance KP, A/V^2");
  cmd->add_option("--l-um", o->l_um, "MOSFET channel length, micrometre");
  cmd->add_option("--lambda", o->lambda, "MOSFET channel-length modulation, 1/V");
  cmd->add_option("--gamma", o->gamma, "MOSFET body-effect coefficient, sqrt(V)");
  cmd->add_option("--phi", o->phi, "MOSFET surface potential 2 phi_F, volt");
  cmd->add_option("--a-vt", o->a_vt, "Pelgrom coefficient A_VT, volt micrometre");
  cmd->add_option("--temperature", o->temperature, "Temperature for kT/C noise and leakage, kelvin");
  cmd->add_option("--gmin", o->gmin, "Junction leakage per MOSFET terminal (SPICE GMIN), siemens");
  cmd->add_flag("--no-body-effect", o->no_body, "MOSFET threshold independent of the source voltage");
  cmd->add_flag("--leakage", o->leakage, "Off channels leak (subthreshold conduction, --g-off)");
  cmd->add_flag("--ideal-clamps", o->ideal_clamps, "Clamp nodes ideally instead of through switches");
  cmd->add_option(
         "--clamp-topology", o->clamp_topology,
         "Channels at a clamped cell end at its supply rail (rail: no spurious minima) or at its node "
         "(node)")
      ->capture_default_str();
  cmd->add_option("--mismatch", o->mismatch, "Pelgrom Vt mismatch of every transistor, drawn from SEED");
  cmd->add_option("--init", o->init, "Initial voltage of every unclamped node, volt")->capture_default_str();
  cmd->add_option("--t-end", o->t_end, "Integrate to this time, seconds");
  cmd->add_flag("--until-settled", o->until_settled, "Integrate until max |v - v_DC| stays <= --settle-tol");
  cmd->add_option("--t-max", o->t_max, "Cap of --until-settled, seconds (hitting it: settled false, exit 1)")
      ->capture_default_str();
  cmd->add_option("--settle-tol", o->settle_tol, "Settling tolerance, volt")->capture_default_str();
  cmd->add_option("--rtol", o->rtol, "CVODE relative tolerance")->capture_default_str();
  cmd->add_option("--atol", o->atol, "CVODE absolute tolerance, volt")->capture_default_str();
  cmd->add_option("--solver", o->solver,
                  "Linear solver: auto|klu|krylov (auto: krylov from 1024 state nodes)")
      ->capture_default_str();
  cmd->add_option("--noise", o->noise_seed, "Add kT/C sampling noise (seeded) to the --out voltages");
  cmd->add_option("--out", o->out,
                  "Write the final node voltages (volts) as a float64 .npy of the grid's shape");
  cmd->add_option("--spice", o->spice,
                  "Write the network as an ngspice netlist (.tran to the end time, uic, .op)");
  cmd->add_flag("--json", o->json, "Print one JSON object on stdout");
  cmd->callback([o, cmd, &run] { run = [o, cmd] { return run_emulate(*o, *cmd); }; });
}

}  // namespace hfgrid::cli
