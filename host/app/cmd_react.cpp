// hfgrid react: reactive planning around obstacles the model does not know (Connolly & Grupen
// 1993, §4; docs/reactive.md).
#include <cmath>

#include "cli_common.h"
#include "hfgrid/core/error.h"
#include "hfgrid/host/react_render.h"
#include "hfgrid/host/react_sim.h"

namespace hfgrid::cli {

namespace {

struct ReactOptions {
  MapOptions truth, known;
  std::string start, goal;
  std::string update = "jacobi";
  std::string backend = "digital";
  std::string controller = "admittance";
  ReactParams params;
  std::string frames;
  int scale = 8;
  bool json = false;
};

int run_react(const ReactOptions& o) {
  if (o.backend == "chip")
    throw InputError(
        "--backend chip: reactive planning on the chip (fields re-settled as the known map changes) is "
        "not implemented yet; the chip plans static maps (hfgrid plan --backend chip); use --backend "
        "digital");
  if (o.backend != "digital") throw InputError("--backend: '" + o.backend + "' is not one of digital|chip");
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
  const Grid truth = load_grid(o.truth);
  MapOptions km = o.known;
  if (km.periodic.empty()) km.periodic = o.truth.periodic;  // one --periodic applies to both maps
  const Grid known = load_grid(km);
  const Coord start = parse_coord(o.start, "--start");
  const Coord goal = parse_coord(o.goal, "--goal");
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
  if (o.json) {
    nlohmann::json path = nlohmann::json::array();
    for (const auto& q : r.path) path.push_back(q);
    print_json({{"reached", r.reached},
                {"reachable", true_reachable},
                {"status", to_string(r.status)},
                {"reason", reason},
                {"steps", r.steps},
                {"contacts", r.contacts},
                {"sensed_cells", r.sensed_cells},
                {"worst_stall_steps", r.worst_stall_steps},
                {"fallback_directions", r.fallback_directions},
                {"path_length", r.path_length},
                {"path", path},
                {"wall_s", r.wall_s}});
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
  cmd->add_option("--map-true", o->truth.path, "The true world (any grid format, n-D .npy included)")
      ->required();
  cmd->add_option("--map-known", o->known.path, "The model's initial map (same size; may lack obstacles)")
      ->required();
  cmd->add_option("--periodic", o->truth.periodic,
                  "Axes that wrap around in both maps, e.g. 0,1 (arm C-space)");
  cmd->add_flag("--invert", o->truth.invert, "Images: bright pixels are blocked (both maps)");
  cmd->add_option("--start", o->start, "Start cell X,Y[,Z...]")->required();
  cmd->add_option("--goal", o->goal, "Goal cell X,Y[,Z...]")->required();
  cmd->add_option("--update", o->update, "Field update while moving: none|jacobi|solver (multigrid V-cycles)")
      ->capture_default_str();
  cmd->add_option("--iters-per-step", o->params.iters_per_step, "Jacobi sweeps or V-cycles per control step")
      ->capture_default_str();
  cmd->add_option("--backend", o->backend, "digital|chip (chip needs the co-simulation, issue 7)")
      ->capture_default_str();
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
  cmd->callback([&run, o]() {
    o->known.invert = o->truth.invert;
    run = [o]() { return run_react(*o); };
  });
}

}  // namespace hfgrid::cli
