// hfgrid plan: harmonic-function paths on a map (Connolly & Grupen 1993, §3): plan_paths
// (hfgrid/planner/plan_request.h), run_scenarios (scenario_runner.h), and through the emulated
// chip plan_on_chip / run_chip_scenarios (hfgrid/chip/plan.h, scenarios.h). docs/planner.md.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

#if HFGRID_HAVE_COSIM
#include "cli_chip.h"
#endif
#include "hfgrid/core/csv.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/map_io.h"
#include "hfgrid/core/progress.h"
#include "hfgrid/planner/path_check.h"
#include "hfgrid/planner/plan_picture.h"
#include "hfgrid/planner/plan_request.h"
#include "hfgrid/planner/scenario_runner.h"
#include "plan_options.h"

namespace hfgrid::cli {

nlohmann::json query_json(const PlanResult& r, double field_s) {
  nlohmann::json pts = nlohmann::json::array();
  for (Index i = 0; i < r.path.size(); ++i) {
    nlohmann::json p = nlohmann::json::array();
    for (double x : r.path.point(i)) p.push_back(x);
    pts.push_back(std::move(p));
  }
  return {{"reachable", r.reachable}, {"reached", r.reached}, {"reason", r.reason},
          {"escapes", r.escapes},     {"path", pts},          {"length", r.path.length_cells},
          {"field_s", field_s},       {"query_s", r.query_s}};
}

nlohmann::json scenario_json(const Scenario& s) {
  return {{"start", s.start}, {"goal", s.goal}, {"line", s.line}};
}

void add_validity(const ValidityReport& v, bool single_start, bool with_seconds, nlohmann::json& out) {
  note("validity: " + std::to_string(v.percent) + "% of " + std::to_string(v.reachable_cells) +
       " reachable free cells");
  if (!single_start) return;
  out["validity_percent"] = v.percent;
  out["validity_reachable_cells"] = v.reachable_cells;
  if (with_seconds) out["validity_s"] = v.seconds;
}

void add_path_world(nlohmann::json& query, const Streamline& path, const PlanMap& map, Index scale) {
  if (!map.frame.metric || map.grid.dims() != 2) return;
  const Index h = map.grid.shape().extent(1);
  nlohmann::json pts = nlohmann::json::array();
  for (const auto& p : path_world(path, map.frame, h, scale)) pts.push_back({p[0], p[1]});
  query["path_world"] = std::move(pts);
}

namespace {

/// The map and its frame (--resolution/--origin for a map without one), and the endpoints given
/// in metres turned into cells of it.
PlanMap load_plan_map(PlanOptions& o, const CLI::App& cmd) {
  PlanMap m;
  m.grid = load_grid(o.map, &m.frame);
  const bool given = cmd.count("--resolution") || cmd.count("--origin");
  if (given) {
    if (m.frame.metric)
      throw InputError("--resolution/--origin: " + o.map.path + " gives its own resolution and origin");
    if (m.grid.dims() != 2)
      throw InputError("--resolution/--origin: metres apply to 2-D maps, " + o.map.path + " is " +
                       std::to_string(m.grid.dims()) + "-D");
    if (!cmd.count("--resolution")) throw InputError("--origin: goes with --resolution (metres per cell)");
    if (!(o.resolution_m > 0.0 && std::isfinite(o.resolution_m)))
      throw InputError("--resolution: must be a positive number of metres per cell");
    m.frame.metric = true;
    m.frame.resolution_m = o.resolution_m;
    m.frame.origin = {0.0, 0.0, 0.0};
    if (!o.origin.empty()) {
      const auto v = parse_number_list(o.origin, "--origin");
      if (v.size() != 2 && v.size() != 3) throw InputError("--origin: X,Y[,YAW] (metres, radians)");
      m.frame.origin = {v[0], v[1], v.size() == 3 ? v[2] : 0.0};
    }
  }
  const auto point = [](const std::string& text, const std::string& what) {
    const auto v = parse_number_list(text, what);
    if (v.size() != 2) throw InputError(what + ": X,Y in metres, got '" + text + "'");
    return std::array<double, 2>{v[0], v[1]};
  };
  if (!o.start_world.empty()) {
    if (!o.start.empty() || !o.starts.empty()) throw InputError("--start-world: not with --start/--starts");
    o.start = format_coord(
        world_point_cell(point(o.start_world, "--start-world"), m.grid, m.frame, "--start-world"));
  }
  for (const auto& g : o.goals_world)
    o.goals.push_back(
        format_coord(world_point_cell(point(g, "--goal-world"), m.grid, m.frame, "--goal-world")));
  return m;
}

}  // namespace

void check_csv_output(const PlanOptions& o) {
  if (o.csv.empty()) return;
  for (const std::string* in : {&o.map.path, &o.scen})
    if (!in->empty() && same_file(o.csv, *in))
      throw InputError("--csv " + o.csv + ": is the input " + *in + "; choose another file");
}

std::function<void(std::size_t, std::size_t)> scen_progress(const std::string& label) {
  if (::isatty(STDERR_FILENO) == 0) return {};
  auto line = std::make_shared<std::unique_ptr<ProgressLine>>();
  return [line, label](std::size_t done, std::size_t total) {
    if (!*line)
      *line = std::make_unique<ProgressLine>(label, total,
                                             [](const std::string& t) { std::cerr << t << std::flush; });
    (*line)->update(done);
  };
}

std::optional<std::size_t> sample(const PlanOptions& o, const CLI::App& cmd) {
  return cmd.count("--sample") ? std::optional<std::size_t>(o.sample) : std::nullopt;
}

namespace {

int run_scen(const PlanOptions& o, const CLI::App& cmd, BoundaryMix mix, const PlanMap& map) {
  if (!o.goals.empty()) throw InputError("--goal: not with --scen (each scenario has its own goal)");
  if (!o.field.empty()) throw InputError("--field: not with --scen (each scenario has its own goal)");
  if (!o.start.empty() || !o.starts.empty()) throw InputError("--start/--starts: not with --scen");
  const ScenarioFields fields = parse_scenario_fields(o.scen_fields, "--scen-fields");
  check_csv_output(o);
  const Grid& grid = map.grid;
  const std::vector<Scenario> chosen =
      select_scenarios(read_scenarios_for(o.scen, o.map.path), sample(o, cmd), o.seed);
  auto runs = run_scenarios(grid, chosen, o.scen, mix, o.ks, {}, !o.png.empty() || o.verify,
                            scen_progress("plan --scen"), o.jobs, fields);
  if (!runs.empty()) {
    const ScenarioRun& r0 = runs.front();
    if (r0.factor_s > 0.0)
      note("plan --scen: the map factored in " + std::to_string(r0.factor_s) + " s, " +
           std::to_string(r0.factor_fields) + " component fields from it");
    if (!r0.factor_note.empty()) note("plan --scen: " + r0.factor_note);
  }
  nlohmann::json out = nlohmann::json::array();
  bool failed = false;
  for (auto& run : runs) {
    nlohmann::json results = nlohmann::json::array();
    const Index crossing_paths = o.verify ? check_crossings(grid, run) : 0;
    for (const auto& r : run.results) {
      nlohmann::json j = scenario_json(r.scenario);
      j.update({{"reachable", r.reachable},
                {"reached", r.reached},
                {"escapes", r.escapes},
                {"length", r.length_cells},
                {"optimal_length", r.scenario.optimal_length}});
      results.push_back(std::move(j));
      if (o.verify) results.back()["blocked_crossings"] = r.blocked_crossings;
    }
    failed |= run.failures > 0 || crossing_paths > 0;
    note("plan --scen " + o.scen + " (" + std::string(to_string(mix)) + ", k = " + std::to_string(run.k) +
         "): " + std::to_string(run.reached) + "/" + std::to_string(run.results.size()) + " reached, " +
         std::to_string(run.failures) + " failures, mean length ratio " +
         std::to_string(run.mean_length_ratio) + ", escapes " + std::to_string(run.escapes));
    out.push_back({{"queries", run.results.size()},
                   {"reached", run.reached},
                   {"failures", run.failures},
                   {"mean_length_ratio", run.mean_length_ratio},
                   {"bc", to_string(mix)},
                   {"k", run.k},
                   {"escapes", run.escapes},
                   {"paths_crossing_blocked", o.verify ? nlohmann::json(crossing_paths) : nlohmann::json()},
                   {"turning_p50_rad", run.turning_p50_rad},
                   {"turning_p95_rad", run.turning_p95_rad},
                   {"turning_p99_rad", run.turning_p99_rad},
                   {"turning_max_rad", run.turning_max_rad},
                   {"turning_per_cell_rad", run.turning_per_cell_rad},
                   {"field_s", run.field_s},
                   {"query_s", run.query_s},
                   {"factor_s", run.factor_s},
                   {"factor_fields", run.factor_fields},
                   {"factor_note", run.factor_note},
                   {"results", std::move(results)}});
  }
  if (!o.csv.empty()) {
    write_text_file(o.csv,
                    scenario_csv(std::filesystem::path(o.map.path).filename().string(), runs, o.verify));
    note("plan --scen: " + std::to_string(chosen.size() * runs.size()) + " rows written to " + o.csv);
  }
  if (!o.png.empty() && !chosen.empty()) {
    // the first scenario's field, every path of the first weight
    Planner pl;
    pl.set_grid(grid);
    pl.set_goals({chosen.front().goal});
    pl.set_boundary(mix, runs.front().k);
    pl.compute_field();
    std::vector<Polyline> paths;
    for (const auto& r : runs.front().results) paths.push_back(to_polyline(r.path));
    write_plan_png(o.png, pl, paths, {});
  }
  if (o.json) print_json(out.size() == 1 ? out[0] : out);
  return failed ? kFailed : kOk;
}

int run_plan(PlanOptions o, const CLI::App& cmd) {
  const BoundaryMix mix = parse_boundary_mix(o.bc);
  if (cmd.count("--k") && mix != BoundaryMix::Mixed) throw InputError("--k: applies to --bc mixed only");
  for (double k : o.ks)
    if (!(k >= 0.0 && k <= 1.0)) throw InputError("--k: must lie in [0, 1], got " + std::to_string(k));
  if (!o.scen.empty() && (!o.start_world.empty() || !o.goals_world.empty()))
    throw InputError("--start-world/--goal-world: not with --scen (each scenario has its own endpoints)");
  const int modes = !o.start.empty() + !o.start_world.empty() + !o.starts.empty() + !o.scen.empty();
  if (modes != 1) throw InputError("plan: give exactly one of --start, --start-world, --starts, --scen");
  if (cmd.count("--sample") && o.scen.empty()) throw InputError("--sample: goes with --scen");
  if (cmd.count("--jobs") && o.scen.empty()) throw InputError("--jobs: goes with --scen");
  if (cmd.count("--scen-fields") && o.scen.empty()) throw InputError("--scen-fields: goes with --scen");
  if (o.jobs < 0)
    throw InputError("--jobs: must be >= 1 (0: one per processor), got " + std::to_string(o.jobs));
  if (cmd.count("--csv") && o.scen.empty()) throw InputError("--csv: goes with --scen (one row per query)");
  if (o.scale < 1) throw InputError("--scale: must be at least 1, got " + std::to_string(o.scale));
  if (o.backend != "digital" && o.backend != "chip")
    throw InputError("--backend: '" + o.backend + "' is not one of digital|chip");
  const PlanMap map = load_plan_map(o, cmd);
#if HFGRID_HAVE_COSIM
  if (o.backend == "chip") return run_plan_chip(o, cmd, mix, map);
  reject_chip_options(cmd, {"--chip-path", "--scale", "--complete"});
#else
  if (o.backend == "chip") throw_unbuilt("--backend chip (the emulated chip)", "HFGRID_WITH_COSIM");
  for (const char* opt : {"--chip-path", "--scale", "--complete"})
    if (cmd.count(opt)) throw InputError(std::string(opt) + ": goes with --backend chip");
#endif
  if (!o.scen.empty()) return run_scen(o, cmd, mix, map);
  if (o.ks.size() != 1) throw InputError("--k: one weight only, except with --scen");
  if (o.goals.empty()) throw InputError("--goal: at least one goal is required");

  PlanRequest req;
  req.grid = map.grid;
  for (const auto& g : o.goals) req.goals.push_back(parse_coord(g, "--goal"));
  req.starts = o.start.empty() ? read_starts(o.starts, req.grid.dims())
                               : std::vector<Coord>{parse_coord(o.start, "--start")};
  req.mix = mix;
  req.k = o.ks.front();
  req.field_path = o.field;
  req.validity = o.validity;
  const PlanResponse res = plan_paths(req);
  for (const auto& w : res.warnings) note("warning: " + w);
  note("field: " + std::to_string(res.field_s) + " s (" + std::string(to_string(mix)) + ")");
  nlohmann::json arr = nlohmann::json::array();
  for (std::size_t i = 0; i < res.results.size(); ++i) {
    const auto& r = res.results[i];
    note("start " + format_coord(req.starts[i]) + ": " + r.reason +
         (r.reached ? ", length " + std::to_string(r.path.length_cells) : "") +
         (r.escapes ? ", escapes " + std::to_string(r.escapes) : ""));
    arr.push_back(query_json(r, res.field_s));
    add_path_world(arr.back(), r.path, map);
  }
  nlohmann::json out = o.start.empty() ? arr : arr[0];
  if (res.validity) add_validity(*res.validity, !o.start.empty(), true, out);
  if (!o.png.empty()) {
    std::vector<Polyline> paths;
    for (const auto& r : res.results) paths.push_back(to_polyline(r.path));
    std::vector<Index> slice;
    for (std::size_t a = 2; a < req.starts.front().size(); ++a) slice.push_back(req.starts.front()[a]);
    write_plan_png(o.png, res.planner, paths, slice);
  }
  if (o.json) print_json(out);
  return res.any_failed() ? kFailed : kOk;
}

}  // namespace

void add_plan_command(CLI::App& app, std::function<int()>& run) {
  auto o = std::make_shared<PlanOptions>();
  auto* cmd =
      app.add_subcommand("plan", "Plan paths by descending the harmonic field (streamlines, paper §3)");
  add_map_options(*cmd, o->map);
  cmd->add_option("--start", o->start, "Start cell X,Y[,Z...]");
  cmd->add_option("--starts", o->starts,
                  "File of starts, one X,Y[,Z...] per line: many queries on one field");
  cmd->add_option("--scen", o->scen, "MovingAI .scen file: each scenario is a query with its own goal");
  cmd->add_option("--sample", o->sample, "With --scen: plan a seeded sample of N scenarios");
  cmd->add_option("--seed", o->seed, "Seed of --sample")->capture_default_str();
  cmd->add_option("--jobs", o->jobs,
                  "With --scen: field components solved at once, one thread each (default 0: one per "
                  "processor)")
      ->capture_default_str();
  cmd->add_option("--scen-fields", o->scen_fields,
                  "With --scen: auto (one factorisation of the map for every goal on 2-D maps with 8 or "
                  "more scenarios), per-scenario (each field solved on its own) or map-factor")
      ->capture_default_str();
  cmd->add_option("--goal", o->goals, "Goal cell X,Y[,Z...] (repeatable; goals in obstacles are dropped)");
  cmd->add_option("--start-world", o->start_world,
                  "Start point X,Y in metres on a metric map (ROS YAML, or --resolution/--origin): its cell "
                  "(a point on a cell face belongs to the cell above and to the right)");
  cmd->add_option("--goal-world", o->goals_world, "Goal point X,Y in metres (repeatable), as --start-world");
  cmd->add_option("--resolution", o->resolution_m,
                  "Metres per cell of a map without its own (.map, .png, .pgm, .npy): paths in metres too "
                  "(path_world)");
  cmd->add_option("--origin", o->origin,
                  "With --resolution: X,Y[,YAW] of the lower-left corner of the map, metres and radians "
                  "(map_server's origin; default 0,0,0)");
  cmd->add_option("--bc", o->bc, "Obstacle boundary condition: dirichlet|neumann|mixed")
      ->capture_default_str();
  cmd->add_option(
      "--k", o->ks,
      "Mixing weight of eq. (9), phi = k phi_D + (1-k) phi_N (with --bc mixed; default 0.5). With --scen "
      "it may repeat: every weight is planned on the same two components");
  cmd->add_option("--field", o->field,
                  "Plan on a field file written earlier (.npy of phi, or of log(1 - phi))");
  cmd->add_flag("--verify", o->verify,
                "With --scen (2-D): check every path against every blocked cell by an independent "
                "separating-axis test; a crossing counts as a failure");
  cmd->add_flag("--validity", o->validity,
                "Also compute the validity score (% of reachable cells whose path arrives)");
  cmd->add_option("--png", o->png, "Write a picture of the field (log10(1 - phi)) with the path(s)");
  cmd->add_flag("--json", o->json, "Print the result as JSON on stdout");
  cmd->add_option("--csv", o->csv,
                  "With --scen: write one CSV row per query (map, line, start, goal, bc, k, reached, length, "
                  "optimal length, escapes, times; docs/planner.md)");
  cmd->add_option("--backend", o->backend,
                  "Where the field comes from: digital (wide-exponent solve) or chip (the emulated chip "
                  "through the host driver)")
      ->capture_default_str();
  cmd->add_option("--chip-path", o->chip_path,
                  "With --backend chip: streamline (host planner on the chip's field) or descent (the chip's "
                  "descent unit)")
      ->capture_default_str();
  cmd->add_option(
         "--scale", o->scale,
         "With --backend chip: downscale the map and endpoints by F (a coarse cell is blocked if any of "
         "its F x F cells is)")
      ->capture_default_str();
  cmd->add_flag(
      "--complete", o->complete,
      "With --backend chip: successive goal expansion (Dirichlet): every reachable cell's path from "
      "the chip's own descent across rounds, no plateau search, no digital field");
#if HFGRID_HAVE_COSIM
  add_chip_options(*cmd, o->chip, false);
#endif
  cmd->callback([o, cmd, &run] { run = [o, cmd] { return run_plan(*o, *cmd); }; });
}

}  // namespace hfgrid::cli
