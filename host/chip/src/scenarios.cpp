#include "hfgrid/chip/scenarios.h"

#include <algorithm>

#include "hfgrid/chip/array_map.h"
#include "hfgrid/chip/complete.h"
#include "hfgrid/core/csv.h"
#include "hfgrid/core/error.h"
#include "hfgrid/planner/planner.h"

namespace hfgrid {

ChipPathMode parse_chip_path_mode(const std::string& text, const std::string& what) {
  if (text == "streamline") return ChipPathMode::Streamline;
  if (text == "descent") return ChipPathMode::Descent;
  throw InputError(what + ": expected streamline or descent, got '" + text + "'");
}

const char* to_string(ChipPathMode m) { return m == ChipPathMode::Streamline ? "streamline" : "descent"; }

namespace {

// A failure's reason without its coordinates, so that reasons can be counted by class.
std::string reason_class(const std::string& r) {
  const auto at = r.find(" at ");
  const auto paren = r.find(" (");
  return r.substr(0, std::min(at, paren));
}

}  // namespace

Index start_plateau_cells(const Grid& grid, const std::vector<ChipReadout>& readouts, BoundaryMix mix,
                          double k, Index start, unsigned adc_bits, Index limit) {
  // the components that carry weight: the Dirichlet one for k > 0, the Neumann one for k < 1; the
  // combination has a direction where any of them has one
  Index cells = limit + 1;
  for (const auto& r : readouts) {
    const bool weighted =
        mix != BoundaryMix::Mixed || (r.obstacle == CellKind::DirichletObstacle ? k > 0.0 : k < 1.0);
    if (weighted)
      cells = std::min(cells, ChipFieldSource::top_plateau_cells(grid, r.codes, start, adc_bits, limit));
  }
  return cells;
}

namespace {

/// Adds one query's outcome to its run's totals.
void record(ChipScenarioRun& run, ChipScenarioResult res) {
  ++run.planned;
  run.reached += res.reached;
  run.field_guided += res.field_guided;
  run.saturated += res.saturated;
  run.escapes += res.escapes;
  if (!res.field_guided) ++run.failure_reasons[reason_class(res.reason)];
  run.results.push_back(std::move(res));
}

}  // namespace

ChipScenarioReport run_chip_scenarios(ChipFieldSource& source, const Grid& fine_map,
                                      const std::vector<Scenario>& scenarios, const std::string& scen_path,
                                      Index factor, BoundaryMix mix, const std::vector<double>& ks,
                                      ChipPathMode mode, bool complete,
                                      const std::function<void(std::size_t, std::size_t)>& progress) {
  if (complete && mix != BoundaryMix::Dirichlet)
    throw InputError(
        "--complete: needs --bc dirichlet (a Neumann dead end is flat: one code over the pocket)");
  for (const auto& s : scenarios) check_scenario(s, fine_map, scen_path);
  if (mode == ChipPathMode::Descent && mix != BoundaryMix::Dirichlet && mix != BoundaryMix::Neumann)
    throw InputError("--chip-path descent: needs --bc dirichlet or neumann (the unit descends one settle)");
  std::vector<double> weights =
      mix == BoundaryMix::Mixed ? ks : std::vector<double>{mix == BoundaryMix::Dirichlet ? 1.0 : 0.0};
  if (weights.empty()) weights.push_back(0.5);
  const Grid coarse = downscale_any_blocked(fine_map, factor);
  const std::vector<Index> comp = free_components(coarse).label;
  const unsigned bits = source.driver().info().adc_bits;
  const Index limit = source.params().plateau_search_cells;

  ChipScenarioReport rep;
  rep.scenarios = static_cast<Index>(scenarios.size());
  rep.runs.resize(weights.size());
  for (std::size_t w = 0; w < weights.size(); ++w) rep.runs[w].k = weights[w];

  // scalable scenarios grouped by scaled goal (one chip field per goal)
  std::map<Index, std::vector<std::size_t>> by_goal;
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    const Coord a = downscale_coord(scenarios[i].start, factor),
                b = downscale_coord(scenarios[i].goal, factor);
    const Index ca = coarse.shape().index(a), cb = coarse.shape().index(b);
    std::string why;
    if (is_blocked(coarse[ca]) || is_blocked(coarse[cb]))
      why = "an endpoint falls on a blocked coarse cell";
    else if (ca == cb)
      why = "start and goal fall on the same coarse cell";
    else if (comp[static_cast<std::size_t>(ca)] != comp[static_cast<std::size_t>(cb)])
      why = "the scaled endpoints lie in different components (a passage closed)";
    if (!why.empty()) {
      ++rep.not_scalable;
      ++rep.not_scalable_reasons[why];
      continue;
    }
    by_goal[cb].push_back(i);
  }

  // Settles in passes of one obstacle kind (all goals Dirichlet, then all Neumann): between two
  // settles of a pass only the goal's words change, and the driver writes only changed words
  // (two bus transfers each, and one APPLY per settle whatever their number).
  std::vector<CellKind> kinds;
  if (mix != BoundaryMix::Neumann) kinds.push_back(CellKind::DirichletObstacle);
  if (mix != BoundaryMix::Dirichlet) kinds.push_back(CellKind::NeumannObstacle);
  Planner pl;
  pl.set_grid(coarse);
  std::map<Index, std::vector<ChipReadout>> stored;  // goal cell -> readouts of the earlier passes
  std::size_t settled = 0;
  const std::size_t to_settle = by_goal.size() * (complete ? 1 : kinds.size());
  const auto tick = [&] {
    if (progress) progress(++settled, to_settle);
  };
  if (complete) {
    CompleteParams cp;
    cp.field = source.params();
    ChipScenarioRun& run = rep.runs[0];
    for (const auto& [goal_cell, members] : by_goal) {
      pl.set_goals({coarse.shape().coord(goal_cell)});
      Grid g = pl.grid();
      g.set_obstacle_kind(CellKind::DirichletObstacle);
      const CompleteResult cr = complete_field(source.driver(), g, cp);
      rep.settles += static_cast<Index>(cr.rounds.size());
      rep.settle_cycles += cr.settle_cycles;
      for (const CompleteRound& rr : cr.rounds)
        rep.max_settle_cycles = std::max(rep.max_settle_cycles, rr.settle_cycles);
      std::vector<Index> starts;
      for (std::size_t i : members)
        starts.push_back(coarse.shape().index(downscale_coord(scenarios[i].start, factor)));
      const std::vector<CompleteDescent> unit = mode == ChipPathMode::Descent
                                                    ? descend_complete(source.driver(), g, cr, cp, starts)
                                                    : std::vector<CompleteDescent>{};
      for (std::size_t m = 0; m < members.size(); ++m) {
        ChipScenarioResult res;
        res.scenario = scenarios[members[m]];
        res.start = downscale_coord(res.scenario.start, factor);
        res.goal = coarse.shape().coord(goal_cell);
        const std::vector<Index> cells = mode == ChipPathMode::Descent ? unit[m].cells : cr.path(starts[m]);
        res.reached = !cells.empty() && cells.back() == goal_cell;
        res.field_guided = res.reached;
        res.reason = res.reached ? "reached" : "the protocol resolved no path from the start";
        res.length_cells = cells.empty() ? 0.0 : static_cast<double>(cells.size() - 1);
        record(run, std::move(res));
      }
      tick();
    }
    return rep;
  }
  for (std::size_t pass = 0; pass < kinds.size(); ++pass)
    for (const auto& [goal_cell, members] : by_goal) {
      pl.set_goals({coarse.shape().coord(goal_cell)});
      auto& rds = stored[goal_cell];
      rds.push_back(source.settle_and_read(pl.grid(), kinds[pass]));
      ++rep.settles;
      rep.settle_cycles += rds.back().settle_cycles;
      rep.max_settle_cycles = std::max(rep.max_settle_cycles, rds.back().settle_cycles);
      tick();
      if (pass + 1 < kinds.size()) continue;  // plan after the last pass
      const Coord goal = coarse.shape().coord(goal_cell);
      pl.set_boundary(mix, mix == BoundaryMix::Mixed ? weights[0] : 0.5);
      const std::vector<ChipReadout> readouts = std::move(rds);
      stored.erase(goal_cell);
      PlanningField base;
      if (mode == ChipPathMode::Streamline)
        base = ChipFieldSource::make_field(pl.grid(), mix, weights[0], readouts, bits);
      for (std::size_t w = 0; w < weights.size(); ++w) {
        ChipScenarioRun& run = rep.runs[w];
        const double k = weights[w];
        if (mode == ChipPathMode::Streamline) pl.set_field(mix == BoundaryMix::Mixed ? base.with_k(k) : base);
        for (std::size_t i : members) {
          ChipScenarioResult res;
          res.scenario = scenarios[i];
          res.start = downscale_coord(scenarios[i].start, factor);
          res.goal = goal;
          const Index sc = coarse.shape().index(res.start);
          if (mode == ChipPathMode::Streamline) {
            const PlanResult r = pl.plan(res.start);
            res.reached = r.reached;
            res.reason = r.reason;
            res.escapes = r.escapes;
            res.length_cells = r.path.length_cells;
            const Index plateau = start_plateau_cells(pl.grid(), readouts, mix, k, sc, bits, limit);
            res.top_plateau_cells = plateau;
            res.saturated = plateau > limit;
            res.field_guided = res.reached && !res.saturated;
            if (res.saturated)
              res.reason = "1 - phi below one LSB at the start (top code over more than " +
                           std::to_string(limit) + " cells around it): no descent direction";
          } else {
            const ChipDescentPath p = source.follow_descent(pl.grid(), readouts[0], res.start);
            res.reached = p.reached;
            res.saturated = p.saturated;
            res.field_guided = p.reached;
            res.reason = p.reason;
            res.escapes = p.escapes;
            res.length_cells = p.length_cells;
          }
          record(run, std::move(res));
        }
      }
    }
  return rep;
}

std::string chip_scenario_csv(const std::string& map, const ChipScenarioReport& rep, BoundaryMix mix,
                              ChipPathMode mode, bool complete) {
  CsvText csv({"map",    "line",           "bucket",         "start_x",       "start_y",       "goal_x",
               "goal_y", "scaled_start_x", "scaled_start_y", "scaled_goal_x", "scaled_goal_y", "bc",
               "k",      "chip_path",      "complete",       "reached",       "field_guided",  "saturated",
               "length", "optimal_length", "escapes",        "reason"});
  const auto flag = [](bool b) { return std::string(b ? "1" : "0"); };
  for (const ChipScenarioRun& run : rep.runs)
    for (const ChipScenarioResult& r : run.results) {
      const Scenario& s = r.scenario;
      csv.add_row({map,
                   std::to_string(s.line),
                   std::to_string(s.bucket),
                   std::to_string(s.start[0]),
                   std::to_string(s.start[1]),
                   std::to_string(s.goal[0]),
                   std::to_string(s.goal[1]),
                   std::to_string(r.start[0]),
                   std::to_string(r.start[1]),
                   std::to_string(r.goal[0]),
                   std::to_string(r.goal[1]),
                   std::string(to_string(mix)),
                   csv_number(run.k),
                   to_string(mode),
                   flag(complete),
                   flag(r.reached),
                   flag(r.field_guided),
                   flag(r.saturated),
                   r.reached ? csv_number(r.length_cells) : "",
                   csv_number(s.optimal_length),
                   std::to_string(r.escapes),
                   r.reason});
    }
  return csv.text();
}

}  // namespace hfgrid
