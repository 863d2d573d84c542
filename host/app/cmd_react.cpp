// hfgrid react: reactive planning around obstacles the model does not know (Connolly & Grupen
// 1993, §4; docs/reactive.md).
#include <cmath>
#include <memory>

#if HFGRID_HAVE_COSIM
#include "cli_chip.h"
#endif
#include "cli_common.h"
#include "hfgrid/chip/array_map.h"
#include "hfgrid/chip/react_field.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/npy.h"
#include "hfgrid/react/render.h"
#include "hfgrid/react/scenarios.h"
#include "hfgrid/react/simulation.h"

namespace hfgrid::cli {

namespace {

struct ReactOptions {
  MapOptions truth, known;
  std::string start, goal;
  std::string update = "jacobi";
  std::string backend = "digital";
  std::string controller = "admittance";
  ReactParams params;
#if HFGRID_HAVE_COSIM
  EmulatedChipOptions chip;
#endif
  std::string chip_bc = "dirichlet";
  std::uint64_t chip_step_cycles = 0;
  Index chip_window = 2;
  std::string field_out;
  std::string random;      ///< FIRST[:COUNT]: the seeded random family instead of the maps
  Index random_size = 32;  ///< the family's grid size
  std::string frames;
  int scale = 8;
  bool json = false;
};

#if HFGRID_HAVE_COSIM
nlohmann::json chip_summary(const ReactOptions& o, const ReactChipStats& st, ChipSession& session) {
  const double hz = o.chip.clock_hz;
  return {{"obstacles", o.chip_bc},
          {"adc_bits", o.chip.adc_bits},
          {"model", o.chip.model},
          {"process", o.chip.process},
          {"step_cycles", o.chip_step_cycles},
          {"initial_bound_cycles", st.initial_bound_cycles},
          {"settles", st.settles},
          {"settle_cycles", st.settle_cycles},
          {"settle_s", static_cast<double>(st.settle_cycles) / hz},
          {"remodels", st.remodels},
          {"words_written", st.words_written},
          {"full_reads", st.full_reads},
          {"window_reads", st.window_reads},
          {"conversions", st.conversions},
          {"cycles", session.chip_cycles()},
          {"sim_time_s", static_cast<double>(session.chip_cycles()) / hz}};
}

std::string chip_note(const ReactChipStats& st, ChipSession& session) {
  return std::to_string(st.settles) + " settles (" + std::to_string(st.settle_cycles) + " cycles), " +
         std::to_string(st.remodels) + " re-programmings (" + std::to_string(st.words_written) +
         " CELL_DATA words), " + std::to_string(st.conversions) + " conversions, " +
         std::to_string(session.chip_cycles()) + " chip cycles";
}

#endif

/// The per-episode keys of the JSON output (the path is added by the single-episode mode only).
nlohmann::json episode_json(const ReactResult& r, const Grid& known) {
  nlohmann::json sensed = nlohmann::json::array();
  for (Index c = 0; c < r.final_model.size(); ++c)
    if (is_blocked(r.final_model[c]) && !is_blocked(known[c]))
      sensed.push_back(r.final_model.shape().coord(c));
  return {{"reached", r.reached},
          {"status", to_string(r.status)},
          {"steps", r.steps},
          {"contacts", r.contacts},
          {"sensed_cells", r.sensed_cells},
          {"sensed", sensed},
          {"entered_obstacle", r.entered_obstacle},
          {"worst_stall_steps", r.worst_stall_steps},
          {"worst_contact_run", r.worst_contact_run},
          {"fallback_directions", r.fallback_directions},
          {"watchdog_steps", r.watchdog_steps},
          {"path_length", r.path_length},
          {"wall_s", r.wall_s}};
}

/// Parses FIRST[:COUNT] of --random.
std::pair<std::uint64_t, long> parse_random(const std::string& text) {
  const auto colon = text.find(':');
  const std::string first = text.substr(0, colon),
                    count = colon == std::string::npos ? "1" : text.substr(colon + 1);
  const auto digits = [](const std::string& t) {
    return !t.empty() && t.size() <= 18 && t.find_first_not_of("0123456789") == std::string::npos;
  };
  if (!digits(first) || !digits(count) || std::stol(count) < 1 || std::stol(count) > 100000)
    throw InputError("--random: '" + text + "' is not FIRST[:COUNT] (seeds, COUNT in 1..100000)");
  return {std::stoull(first), std::stol(count)};
}

/// --random FIRST[:COUNT]: the seeded family of react/scenarios.h, every episode on one field backend
/// (one chip for all of them: the driver rewrites only the CELL_DATA words that differ).
int run_family(const ReactOptions& o, ReactParams p, const ReactChipParams& cp) {
  const auto [first, count] = parse_random(o.random);
  if (o.random_size < 8 || o.random_size > 1024) throw InputError("--random-size: must be in 8..1024");
  [[maybe_unused]] const bool chip = o.backend == "chip";
#if HFGRID_HAVE_COSIM
  if (chip && o.random_size > static_cast<Index>(o.chip.array))
    throw InputError("--random-size: " + std::to_string(o.random_size) + " does not fit the " +
                     std::to_string(o.chip.array) + "x" + std::to_string(o.chip.array) + " array (--array)");
  std::unique_ptr<ChipSession> session;
  ReactChipStats st;
  if (chip) {
    session = std::make_unique<ChipSession>(o.chip);
    p.field = chip_react_field(session->source(), cp, &st);
  }
#else
  (void)cp;  // run_react refused --backend chip
#endif
  const ReactFamilyResult fam =
      run_react_family(first, count, o.random_size, p, [](const ReactFamilyEpisode& e) {
        note("react --random seed " + std::to_string(e.seed) + ": " + e.result.reason);
      });
  nlohmann::json episodes = nlohmann::json::array();
  for (const ReactFamilyEpisode& e : fam.episodes) {
    nlohmann::json j = episode_json(e.result, e.scenario.known);
    j["seed"] = e.seed;
    j["start"] = e.scenario.start;
    j["goal"] = e.scenario.goal;
    episodes.push_back(std::move(j));
  }
  std::string chip_text;
  nlohmann::json chip_json;
#if HFGRID_HAVE_COSIM
  if (chip) {
    chip_text = "; chip: " + chip_note(st, *session);
    chip_json = chip_summary(o, st, *session);
  }
#endif
  note("react --random " + o.random + " (" + std::to_string(o.random_size) + "x" +
       std::to_string(o.random_size) + ", " + o.backend + "): " + std::to_string(fam.reached) + "/" +
       std::to_string(count) + " reached, " + std::to_string(fam.entered_obstacle) +
       " entered a true obstacle, worst stall " + std::to_string(fam.worst_stall_steps) + " steps, " +
       std::to_string(fam.fallback_directions) + " of " + std::to_string(fam.steps) +
       " directions from the wide field" + chip_text);
  if (o.json)
    print_json({{"backend", o.backend},
                {"runs", count},
                {"size", o.random_size},
                {"reached", fam.reached},
                {"entered_obstacle", fam.entered_obstacle},
                {"worst_stall_steps", fam.worst_stall_steps},
                {"worst_contact_run", fam.worst_contact_run},
                {"fallback_directions", fam.fallback_directions},
                {"watchdog_steps", fam.watchdog_steps},
                {"steps", fam.steps},
                {"episodes", episodes},
                {"chip", chip_json},
                {"wall_s", fam.wall_s}});
  return fam.ok() ? kOk : kFailed;
}

int run_react(const ReactOptions& o, const CLI::App& cmd) {
  if (o.backend != "digital" && o.backend != "chip")
    throw InputError("--backend: '" + o.backend + "' is not one of digital|chip");
  const bool chip = o.backend == "chip";
#if HFGRID_HAVE_COSIM
  if (!chip) reject_chip_options(cmd, {"--chip-bc", "--chip-step-cycles", "--chip-window"});
#else
  if (chip) throw_unbuilt("--backend chip (the emulated chip)", "HFGRID_WITH_COSIM");
  for (const char* opt : {"--chip-bc", "--chip-step-cycles", "--chip-window"})
    if (cmd.count(opt)) throw InputError(std::string(opt) + ": goes with --backend chip");
#endif
  if (chip && cmd.count("--iters-per-step"))
    throw InputError(
        "--iters-per-step: the chip's field re-settles in analog time; set --chip-step-cycles instead");
  if (chip && cmd.count("--update") && o.update != "none")
    throw InputError("--update " + o.update +
                     ": the chip's field re-settles in analog time (--chip-step-cycles); with --backend chip "
                     "only --update none applies (sensed cells are not sent to the chip, Fig. 7)");
#if HFGRID_HAVE_COSIM
  if (chip && cmd.count("--settle-cycles") && o.chip.settle_cycles == 0)
    throw InputError("--settle-cycles: must be >= 1");
#endif
  ReactParams p = o.params;
  p.update = parse_react_update(o.update);
  if (o.controller == "admittance")
    p.controller = ReactController::Admittance;
  else if (o.controller == "gradient")
    p.controller = ReactController::GradientDescent;
  else
    throw InputError("--controller: '" + o.controller + "' is not one of admittance|gradient");
  if (!o.frames.empty() && p.frame_every == 0) p.frame_every = std::max<long>(1, p.max_steps / 400);
  if (o.scale < 1 || o.scale > 64) throw InputError("--scale: must be in 1..64");
  const bool family = !o.random.empty();
  if (family) {
    for (const char* opt : {"--map-true", "--map-known", "--start", "--goal", "--periodic", "--invert",
                            "--frames", "--field-out"})
      if (cmd.count(opt))
        throw InputError(std::string(opt) + ": not with --random (the family makes its maps)");
  } else {
    for (const char* opt : {"--map-true", "--map-known", "--start", "--goal"})
      if (!cmd.count(opt)) throw InputError(std::string(opt) + ": required (or --random FIRST[:COUNT])");
    if (cmd.count("--random-size")) throw InputError("--random-size: goes with --random");
  }
  ReactChipParams cp;
  if (chip) {
    if (o.chip_bc == "dirichlet")
      cp.obstacle = CellKind::DirichletObstacle;
    else if (o.chip_bc == "neumann")
      cp.obstacle = CellKind::NeumannObstacle;
    else
      throw InputError("--chip-bc: '" + o.chip_bc + "' is not one of dirichlet|neumann");
    cp.step_cycles = o.chip_step_cycles;
    cp.window = o.chip_window;
    if (cp.window < 1) throw InputError("--chip-window: must be >= 1");
  }
  if (family) return run_family(o, p, cp);

  const Grid truth = load_grid(o.truth);
  MapOptions km = o.known;
  if (km.periodic.empty()) km.periodic = o.truth.periodic;  // one --periodic applies to both maps
  const Grid known = load_grid(km);
  const Coord start = parse_coord(o.start, "--start");
  const Coord goal = parse_coord(o.goal, "--goal");
#if HFGRID_HAVE_COSIM
  std::unique_ptr<ChipSession> session;
  ReactChipStats chip_stats;
  if (chip) {
    // sizes before the chip is opened (elaboration takes a while)
    check_fits_array(truth, o.chip.array, o.chip.array, "--map-true " + o.truth.path);
    session = std::make_unique<ChipSession>(o.chip);
    p.field = chip_react_field(session->source(), cp, &chip_stats);
  }
#endif
  ReactResult r = simulate_react(truth, known, start, goal, p, o.truth.path, km.path);
  // The simulator knows the true world: say whether the goal was reachable at all.
  const bool true_reachable = grid_connected(truth, truth.shape().index(start), truth.shape().index(goal));
  std::string reason = r.reason;
  if (!r.reached && !true_reachable)
    reason += "; the goal is unreachable in the true world (" + o.truth.path + ")";
  note("react: " + reason + ", " + std::to_string(r.contacts) + " contact steps, " +
       std::to_string(r.sensed_cells) + " cells sensed, worst stall " + std::to_string(r.worst_stall_steps) +
       " steps, path " + std::to_string(r.path_length) + " cells, " + std::to_string(r.wall_s) + " s");
  if (!o.frames.empty()) {
    std::vector<Index> slice;
    for (int a = 2; a < truth.dims(); ++a) slice.push_back(goal[static_cast<std::size_t>(a)]);
    const std::string strip = write_react_frames(o.frames, truth, known, r.frames, o.scale, 6, slice);
    note("react: " + std::to_string(r.frames.size()) + " frames and " + strip + " written");
  }
  if (!o.field_out.empty()) {
    write_npy_field(o.field_out, r.final_model.shape(), r.final_field);
    note("react: final field (u = 1 - phi) written to " + o.field_out);
  }
  nlohmann::json chip_json;
#if HFGRID_HAVE_COSIM
  if (chip) {
    chip_json = chip_summary(o, chip_stats, *session);
    note("react --backend chip: " + chip_note(chip_stats, *session) + "; " +
         std::to_string(r.fallback_directions) + " of " + std::to_string(r.steps) +
         " directions from the host's wide field");
  }
#endif
  if (o.json) {
    nlohmann::json out = episode_json(r, known);
    out["backend"] = o.backend;
    out["reachable"] = true_reachable;
    out["reason"] = reason;
    out["chip"] = chip_json;
    nlohmann::json path = nlohmann::json::array();
    for (const auto& q : r.path) path.push_back(q);
    out["path"] = path;
    print_json(out);
  }
  if (r.entered_obstacle) return kFailed;
  if (r.reached || !true_reachable) return kOk;  // unreachable is an answer, not a failure
  return kFailed;
}

}  // namespace

void add_react_command(CLI::App& app, std::function<int()>& run) {
  auto o = std::make_shared<ReactOptions>();
  auto* cmd =
      app.add_subcommand("react",
                         "Reactive planning: drive an effector by the harmonic field and admittance control "
                         "(eq. 10) through a true world with obstacles the model does not know, updating "
                         "the field as they are sensed (paper §4)");
  cmd->add_option("--map-true", o->truth.path, "The true world (any grid format, n-D .npy included)");
  cmd->add_option("--map-known", o->known.path, "The model's initial map (same size; may lack obstacles)");
  cmd->add_option("--random", o->random,
                  "FIRST[:COUNT]: run the seeded random family (known rectangles + hidden ones) instead of "
                  "the maps; a summary and one entry per episode");
  cmd->add_option("--random-size", o->random_size, "Grid size of the --random family")->capture_default_str();
  cmd->add_option("--periodic", o->truth.periodic,
                  "Axes that wrap around in both maps, e.g. 0,1 (arm C-space)");
  cmd->add_flag("--invert", o->truth.invert, "Images: bright pixels are blocked (both maps)");
  cmd->add_option("--start", o->start, "Start cell X,Y[,Z...]");
  cmd->add_option("--goal", o->goal, "Goal cell X,Y[,Z...]");
  cmd->add_option("--update", o->update, "Field update while moving: none|jacobi|solver (multigrid V-cycles)")
      ->capture_default_str();
  cmd->add_option("--iters-per-step", o->params.iters_per_step, "Jacobi sweeps or V-cycles per control step")
      ->capture_default_str();
  cmd->add_option("--backend", o->backend,
                  "digital|chip (the field is read from the emulated chip, re-settling in analog time)")
      ->capture_default_str();
#if HFGRID_HAVE_COSIM
  add_chip_options(*cmd, o->chip, false);
#endif
  cmd->add_option("--chip-bc", o->chip_bc,
                  "Chip obstacles: dirichlet|neumann (every obstacle, sensed ones too)")
      ->capture_default_str();
  cmd->add_option("--chip-step-cycles", o->chip_step_cycles,
                  "Analog time per control step while the array re-settles, clock cycles (0: the whole "
                  "settle bound in one step)")
      ->capture_default_str();
  cmd->add_option("--chip-window", o->chip_window,
                  "Cells read on each side of the effector per step while the array re-settles")
      ->capture_default_str();
  cmd->add_option("--field-out", o->field_out, "Write the final field u = 1 - phi (.npy, the map's shape)");
  cmd->add_option("--controller", o->controller, "admittance (eq. 10) | gradient (plain descent, baseline)")
      ->capture_default_str();
  cmd->add_option("--max-steps", o->params.max_steps, "Step budget")->capture_default_str();
  cmd->add_option("--step", o->params.step_cells, "Effector step length, cells, in (0, 0.5]")
      ->capture_default_str();
  cmd->add_option("--eps-eq", o->params.eps_eq, "eps_EQ of eq. (12)")->capture_default_str();
  cmd->add_option("--frames", o->frames, "Write PNG frames and strip.png into this directory");
  cmd->add_option("--frame-every", o->params.frame_every, "Steps between frames (default max-steps/400)");
  cmd->add_option("--scale", o->scale, "Pixels per cell in frames")->capture_default_str();
  cmd->add_flag("--json", o->json, "Print the result as JSON on stdout");
  cmd->callback([&run, o, cmd]() {
    o->known.invert = o->truth.invert;
    run = [o, cmd]() { return run_react(*o, *cmd); };
  });
}

}  // namespace hfgrid::cli
