// hfgrid cosim: one program-settle-readout run of the emulated chip (rtl + analog core in one
// SystemC simulation) through the host driver, scored against the digital reference solution
// quantised to the ADC (run_cosim, hfgrid/chip/cosim_run.h). docs/chip-driver.md.
#include <cmath>

#include "cli_chip.h"
#include "cli_common.h"
#include "hfgrid/chip/array_map.h"
#include "hfgrid/chip/complete.h"
#include "hfgrid/chip/cosim_run.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/npy.h"
#include "hfgrid/core/stopwatch.h"

namespace hfgrid::cli {

namespace {

struct CosimOptions {
  MapOptions map;
  EmulatedChipOptions chip;
  std::vector<std::string> goals, traces;
  std::string bc = "dirichlet";
  std::string codes_out, complete_out;
  bool complete = false;
  double k = 0.5;
  Index scale = 1;
  bool json = false;
};

nlohmann::json num(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

int run_cosim_cmd(const CosimOptions& o, const CLI::App& cmd) {
  const auto t0 = SteadyClock::now();
  CosimRequest req;
  req.mix = parse_boundary_mix(o.bc);
  req.k = o.k;
  if (req.mix == BoundaryMix::Given) throw InputError("--bc: dirichlet, neumann or mixed");
  if (cmd.count("--k") && req.mix != BoundaryMix::Mixed) throw InputError("--k: applies to --bc mixed only");
  if (!(o.k >= 0.0 && o.k <= 1.0)) throw InputError("--k: must lie in [0, 1], got " + std::to_string(o.k));
  if (cmd.count("--settle-cycles") && o.chip.settle_cycles == 0)
    throw InputError("--settle-cycles: must be at least 1 (0 would never settle)");
  if (o.goals.empty()) throw InputError("--goal: at least one goal is required");
  if (o.complete && req.mix != BoundaryMix::Dirichlet)
    throw InputError(
        "--complete: needs --bc dirichlet. Neumann obstacles leave every dead end flat (one "
        "code over the pocket), so goal expansion would resolve one layer of it a round; mixed "
        "fields take a Neumann settle too (docs/chip-driver.md, \"A complete field through the "
        "chip\")");
  if (!o.complete_out.empty() && !o.complete) throw InputError("--complete-out: needs --complete");
  req.map = load_grid(o.map);
  if (o.scale != 1) req.map = downscale_any_blocked(req.map, o.scale);
  check_fits_array(req.map, o.chip.array, o.chip.array, "--map " + o.map.path);
  std::vector<Coord> goals;
  for (const auto& g : o.goals) {
    Coord c = parse_coord(g, "--goal");
    if (c.size() != 2) throw InputError("--goal " + g + ": the chip's maps are 2-D (X,Y)");
    goals.push_back(downscale_coord(c, o.scale));
  }
  std::vector<std::string> warnings;
  place_goals(req.map, goals, warnings);
  for (const auto& w : warnings) note("warning: " + w);
  EmulatedChipOptions co = o.chip;
  for (const auto& t : o.traces) {
    const Coord c = downscale_coord(parse_coord(t, "--trace"), o.scale);
    if (c.size() != 2 || !req.map.shape().contains(c)) throw InputError("--trace " + t + ": outside the map");
    co.traced_nodes.push_back(array_node(req.map, req.map.shape().index(c), co.array));
  }

  ChipSession s(co);
  const emulator::EmulatorParams& analog = s.analog_params();
  if (!emulator::design_rule_ok(analog)) note(emulator::design_rule_warning(analog));
  note(s.driver().info().to_string());
  const CosimReport rep = run_cosim(s, req);
  nlohmann::json settles = nlohmann::json::array();
  for (const CosimSettle& st : rep.settles) {
    const SettleBound& b = st.bound;
    note(std::string(to_string(st.obstacle)) + " settle: " + std::to_string(st.settle_cycles) +
         " cycles (bound " + std::to_string(b.cycles) + ", tau " + std::to_string(b.tau_s * 1e9) +
         " ns, lambda_min " + std::to_string(b.lambda_min) + "), emulator alone within 1/2 LSB after " +
         std::to_string(st.emulator_half_lsb_s * 1e9) + " ns; max error " + std::to_string(st.max_lsb_error) +
         " LSB vs the digital reference; read-out " + std::to_string(st.readout_cycles) + " cycles");
    settles.push_back({{"obstacle", to_string(st.obstacle)},
                       {"settle_cycles", st.settle_cycles},
                       {"bound_cycles", b.cycles},
                       {"tau_s", b.tau_s},
                       {"lambda_min", b.lambda_min},
                       {"lambda_rayleigh", b.lambda_ray},
                       {"bound_iterations", b.iterations},
                       {"nodes", b.nodes},
                       {"floating_cells", b.floating},
                       {"settle_s", st.settle_s},
                       {"emulator_half_lsb_s", st.emulator_half_lsb_s},
                       {"max_lsb_error_vs_reference", st.max_lsb_error},
                       {"max_code_error_vs_reference", st.max_code_error},
                       {"readout_cycles", st.readout_cycles},
                       {"readout_s", static_cast<double>(st.readout_cycles) / s.spec().clock_hz},
                       {"readout_vs_settle_ratio", num(static_cast<double>(st.readout_cycles) /
                                                       static_cast<double>(st.settle_cycles))}});
  }
  if (!o.codes_out.empty()) {
    // the codes of every settle, x fastest, one map-sized plane a settle (dirichlet before neumann)
    const Index mw = req.map.shape().extent(0), mh = req.map.shape().extent(1);
    std::vector<double> planes;
    for (const CosimSettle& st : rep.settles) planes.insert(planes.end(), st.codes.begin(), st.codes.end());
    const GridShape shape = rep.settles.size() == 1
                                ? GridShape({mw, mh})
                                : GridShape({mw, mh, static_cast<Index>(rep.settles.size())});
    write_npy_field(o.codes_out, shape, planes);
  }
  const double wall_s = seconds_since(t0);
  nlohmann::json out = {{"cycles", rep.cycles},
                        {"sim_time_s", rep.sim_time_s},
                        {"settle_cycles", rep.settle_cycles},
                        {"max_lsb_error_vs_reference", rep.max_lsb_error},
                        {"max_code_error_vs_reference", rep.max_code_error},
                        {"wall_s", wall_s},
                        {"array", rep.info.width},
                        {"adc_bits", rep.info.adc_bits},
                        {"adcs", rep.info.adc_lanes},
                        {"bc", to_string(req.mix)},
                        {"mode", co.mode},
                        {"model", co.model},
                        {"process", co.process},
                        {"clamp_topology", to_string(analog.clamp_topology)},
                        {"design_rule_ok", emulator::design_rule_ok(analog)},
                        {"transfers", rep.transfers},
                        {"settle_vs_emulator_ratio", num(rep.settle_vs_emulator_ratio)},
                        {"settles", settles}};
  if (req.mix == BoundaryMix::Mixed) {
    out["k"] = o.k;
    out["mixed_lsb_error_vs_reference"] = rep.mixed_lsb_error;
  }
  if (o.complete) {
    CompleteParams cp;
    cp.field = s.source().params();
    cp.clock_cycles = [&s] { return s.chip_cycles(); };
    Grid g = req.map;
    g.set_obstacle_kind(CellKind::DirichletObstacle);
    const CompleteResult cr = complete_field(s.driver(), g, cp);
    nlohmann::json rounds = nlohmann::json::array();
    for (const CompleteRound& r : cr.rounds)
      rounds.push_back({{"resolved", r.resolved},
                        {"words_written", r.words_written},
                        {"settle_cycles", r.settle_cycles},
                        {"program_cycles", r.program_cycles},
                        {"readout_cycles", r.readout_cycles},
                        {"band", {r.band_x0, r.band_y0, r.band_x1, r.band_y1}}});
    out["validity_percent"] = cr.validity_percent;
    out["rounds"] = cr.rounds.size();
    out["settle_count"] = cr.rounds.size();
    out["chip_time_s"] = cr.chip_time_s;
    out["complete"] = {{"reachable", cr.reachable},         {"resolved", cr.resolved},
                       {"chip_cycles", cr.chip_cycles},     {"settle_cycles", cr.settle_cycles},
                       {"words_written", cr.words_written}, {"rounds", rounds}};
    note("cosim --complete: " + std::to_string(cr.resolved) + " of " + std::to_string(cr.reachable) +
         " reachable cells resolved (" + std::to_string(cr.validity_percent) + " %) in " +
         std::to_string(cr.rounds.size()) + " rounds, chip time " + std::to_string(cr.chip_time_s * 1e6) +
         " us");
    if (!o.complete_out.empty()) {
      // plane 0: the round that resolved each cell (0 goal, -1 not resolved); plane 1: the cell
      // its path steps to (x + W y, -1 none)
      const Index mw = req.map.shape().extent(0), mh = req.map.shape().extent(1);
      std::vector<double> planes(cr.round_of_cell.begin(), cr.round_of_cell.end());
      planes.insert(planes.end(), cr.next_cell.begin(), cr.next_cell.end());
      write_npy_field(o.complete_out, GridShape({mw, mh, 2}), planes);
    }
    out["wall_s"] = seconds_since(t0);
  }
  note("cosim: " + std::to_string(rep.cycles) + " cycles, " + std::to_string(rep.sim_time_s * 1e6) +
       " us simulated, max error " + std::to_string(rep.max_lsb_error) + " LSB vs the digital reference, " +
       std::to_string(wall_s) + " s wall");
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
  cmd->add_option("--codes", o->codes_out,
                  "Write the codes read as a float64 .npy (one map-sized plane a settle; x fastest)");
  cmd->add_flag(
      "--complete", o->complete,
      "Then run successive goal expansion (needs --bc dirichlet): validity, rounds and chip time of a "
      "complete field through the chip's own operations");
  cmd->add_option("--complete-out", o->complete_out,
                  "With --complete: write each cell's round and path step as a float64 .npy (W x H x 2)");
  add_chip_options(*cmd, o->chip, true);
  cmd->add_flag("--json", o->json, "Print the result as JSON on stdout");
  cmd->callback([o, cmd, &run] { run = [o, cmd] { return run_cosim_cmd(*o, *cmd); }; });
}

}  // namespace hfgrid::cli
