// hfgrid plan --backend chip: the field comes from the emulated chip through the host driver
// (plan_on_chip, run_chip_scenarios: hfgrid/chip/plan.h, scenarios.h), the map and endpoints
// downscaled by --scale first; --chip-path descent follows the chip's descent unit.
#include <filesystem>

#include "cli_chip.h"
#include "hfgrid/chip/array_map.h"
#include "hfgrid/chip/plan.h"
#include "hfgrid/chip/scenarios.h"
#include "hfgrid/core/csv.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/map_io.h"
#include "hfgrid/core/stopwatch.h"
#include "hfgrid/planner/plan_picture.h"
#include "hfgrid/planner/plan_request.h"
#include "hfgrid/planner/scenario_runner.h"
#include "plan_options.h"

namespace hfgrid::cli {

namespace {

nlohmann::json chip_run_json(const ChipScenarioRun& run, const ChipScenarioReport& rep, BoundaryMix mix) {
  nlohmann::json results = nlohmann::json::array();
  for (const auto& r : run.results) {
    nlohmann::json j = scenario_json(r.scenario);
    j.update({{"scaled_start", r.start},
              {"scaled_goal", r.goal},
              {"reached", r.reached},
              {"field_guided", r.field_guided},
              {"saturated", r.saturated},
              {"top_plateau_cells", r.top_plateau_cells},
              {"reason", r.reason},
              {"escapes", r.escapes},
              {"length", r.length_cells}});
    results.push_back(std::move(j));
  }
  nlohmann::json reasons = nlohmann::json::object();
  for (const auto& [why, n] : run.failure_reasons) reasons[why] = n;
  nlohmann::json skipped = nlohmann::json::object();
  for (const auto& [why, n] : rep.not_scalable_reasons) skipped[why] = n;
  return {{"scenarios", rep.scenarios},
          {"not_scalable", rep.not_scalable},
          {"not_scalable_reasons", skipped},
          {"queries", run.planned},
          {"reached", run.reached},
          {"field_guided", run.field_guided},
          {"failures", run.planned - run.field_guided},
          {"saturated", run.saturated},
          {"failure_reasons", reasons},
          {"escapes", run.escapes},
          {"bc", to_string(mix)},
          {"k", run.k},
          {"settles", rep.settles},
          {"mean_settle_cycles",
           rep.settles ? static_cast<double>(rep.settle_cycles) / static_cast<double>(rep.settles) : 0.0},
          {"max_settle_cycles", rep.max_settle_cycles},
          {"results", std::move(results)}};
}

}  // namespace

int run_plan_chip(const PlanOptions& o, const CLI::App& cmd, BoundaryMix mix, const PlanMap& map) {
  if (!o.field.empty()) throw InputError("--field: not with --backend chip (the chip computes the field)");
  if (cmd.count("--jobs"))
    throw InputError("--jobs: not with --backend chip (one emulated chip settles one field at a time)");
  if (cmd.count("--settle-cycles") && o.chip.settle_cycles == 0)
    throw InputError("--settle-cycles: must be at least 1 (0 would never settle)");
  const ChipPathMode mode = parse_chip_path_mode(o.chip_path);
  if (mode == ChipPathMode::Descent && mix == BoundaryMix::Mixed)
    throw InputError(
        "--chip-path descent: needs --bc dirichlet or neumann (the descent unit descends one settle)");
  if (mode == ChipPathMode::Descent && (o.validity || o.verify))
    throw InputError("--validity/--verify: go with --chip-path streamline");
  if (!o.png.empty() && mode == ChipPathMode::Descent)
    throw InputError("--png: goes with --chip-path streamline");
  if (o.complete && mix != BoundaryMix::Dirichlet)
    throw InputError(
        "--complete: needs --bc dirichlet (a Neumann dead end is flat: one code over the pocket; "
        "docs/chip-driver.md, \"A complete field through the chip\")");
  if (o.complete && (o.validity || o.verify))
    throw InputError("--validity/--verify: not with --complete (the protocol resolves every reachable cell)");
  const auto t0 = SteadyClock::now();
  const Grid& fine = map.grid;
  if (!o.scen.empty()) {
    if (!o.goals.empty() || !o.start.empty() || !o.starts.empty())
      throw InputError("--goal/--start/--starts: not with --scen");
    check_csv_output(o);
    const std::vector<Scenario> chosen =
        select_scenarios(read_scenarios_for(o.scen, o.map.path), sample(o, cmd), o.seed);
    // check sizes before opening the chip
    const Grid coarse = downscale_any_blocked(fine, o.scale);
    check_fits_array(coarse, o.chip.array, o.chip.array, "--map " + o.map.path);
    ChipSession s(o.chip);
    const ChipScenarioReport rep =
        run_chip_scenarios(s.source(), fine, chosen, o.scen, o.scale, mix, o.ks, mode, o.complete,
                           scen_progress("plan --backend chip --scen (settles)"));
    if (!o.csv.empty()) {
      write_text_file(o.csv, chip_scenario_csv(std::filesystem::path(o.map.path).filename().string(), rep,
                                               mix, mode, o.complete));
      note("plan --backend chip --scen: rows written to " + o.csv);
    }
    nlohmann::json out = nlohmann::json::array();
    bool failed = false;
    for (const auto& run : rep.runs) {
      failed |= run.field_guided < run.planned;
      note("plan --backend chip --scen " + o.scen + " (" + std::string(to_string(mix)) + ", k = " +
           std::to_string(run.k) + ", " + to_string(mode) + "): " + std::to_string(run.field_guided) + "/" +
           std::to_string(run.planned) + " reached by the field (" + std::to_string(run.reached) +
           " reached), " + std::to_string(rep.not_scalable) + " of " + std::to_string(rep.scenarios) +
           " not scalable, escapes " + std::to_string(run.escapes));
      out.push_back(chip_run_json(run, rep, mix));
      out.back()["chip_path"] = to_string(mode);
      out.back()["complete"] = o.complete;
      out.back()["adc_bits"] = s.driver().info().adc_bits;
      out.back()["model"] = o.chip.model;
      out.back()["cycles"] = s.chip_cycles();
      out.back()["wall_s"] = seconds_since(t0);
    }
    if (o.json) print_json(out.size() == 1 ? out[0] : out);
    return failed ? kFailed : kOk;
  }
  if (o.ks.size() != 1) throw InputError("--k: one weight only, except with --scen");
  if (o.goals.empty()) throw InputError("--goal: at least one goal is required");
  check_fits_array(downscale_any_blocked(fine, o.scale), o.chip.array, o.chip.array, "--map " + o.map.path);
  ChipPlanRequest req;
  req.map = fine;
  req.scale = o.scale;
  for (const auto& g : o.goals) req.goals.push_back(parse_coord(g, "--goal"));
  req.starts = o.start.empty() ? read_starts(o.starts, fine.dims())
                               : std::vector<Coord>{parse_coord(o.start, "--start")};
  req.mix = mix;
  req.k = o.ks.front();
  req.mode = mode;
  req.validity = o.validity;
  req.complete = o.complete;
  ChipPlanSetup setup = prepare_chip_plan(std::move(req));
  for (const auto& w : setup.warnings) note("warning: " + w);
  ChipSession s(o.chip);
  const ChipPlanResponse res = plan_on_chip(s.source(), setup);
  nlohmann::json arr = nlohmann::json::array();
  for (std::size_t i = 0; i < res.queries.size(); ++i) {
    const ChipPlanQuery& q = res.queries[i];
    const PlanResult& r = q.result;
    note("start " + format_coord(setup.scaled_starts[i]) + ": " +
         (q.saturated ? "1 - phi below one LSB at the start; " : "") + r.reason +
         (r.reached ? ", length " + std::to_string(r.path.length_cells) : "") +
         (r.escapes ? ", escapes " + std::to_string(r.escapes) : ""));
    arr.push_back(query_json(r, res.field_s));
    add_path_world(arr.back(), r.path, map, o.scale);
    arr.back()["field_guided"] = q.field_guided;
    arr.back()["saturated"] = q.saturated;
    if (o.complete) {
      arr.back()["chip_steps"] = q.chip_steps;
      arr.back()["steps"] = q.chip_steps;
      arr.back()["unit_steps"] = q.unit_steps;
    }
  }
  nlohmann::json out = o.start.empty() ? arr : arr[0];
  if (!o.start.empty()) {
    out["backend"] = "chip";
    out["chip_path"] = to_string(mode);
    out["adc_bits"] = s.driver().info().adc_bits;
    out["scaled_start"] = setup.scaled_starts.front();
    out["cycles"] = s.chip_cycles();
    out["settle_cycles"] = res.settle_cycles;
  }
  if (res.complete) {
    const CompleteResult& cr = *res.complete;
    const nlohmann::json cj = {{"rounds", cr.rounds.size()},
                               {"settle_count", cr.rounds.size()},
                               {"validity_percent", cr.validity_percent},
                               {"reachable", cr.reachable},
                               {"resolved", cr.resolved},
                               {"settle_cycles", cr.settle_cycles}};
    note("plan --backend chip --complete: " + std::to_string(cr.resolved) + " of " +
         std::to_string(cr.reachable) + " reachable cells resolved in " + std::to_string(cr.rounds.size()) +
         " rounds");
    if (o.start.empty())
      out = {{"queries", out}, {"complete", cj}};
    else
      out["complete"] = cj;
  }
  if (res.validity) add_validity(*res.validity, !o.start.empty(), false, out);
  if (!o.png.empty()) {
    std::vector<Polyline> paths;
    for (const auto& q : res.queries) paths.push_back(to_polyline(q.result.path));
    if (res.complete) {
      // the rounds of goal expansion (the band each round resolved), the paths over them
      const std::vector<int>& rounds = res.complete->round_of_cell;
      write_cells_png(o.png, setup.planner.grid(), std::vector<double>(rounds.begin(), rounds.end()), paths,
                      {});
    } else {
      write_plan_png(o.png, setup.planner, paths, {});
    }
  }
  if (o.json) print_json(out);
  return res.any_failed() ? kFailed : kOk;
}

}  // namespace hfgrid::cli
