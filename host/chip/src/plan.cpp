// Path queries through the chip (plan.h).
#include "hfgrid/chip/plan.h"

#include "hfgrid/chip/array_map.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/stopwatch.h"

namespace hfgrid {

bool ChipPlanResponse::any_failed() const {
  for (const auto& q : queries)
    if (q.result.reachable && !q.field_guided) return true;
  return false;
}

ChipPlanSetup prepare_chip_plan(ChipPlanRequest req) {
  if (req.mode == ChipPathMode::Descent && req.mix == BoundaryMix::Mixed)
    throw InputError(
        "--chip-path descent: needs --bc dirichlet or neumann (the descent unit descends one settle)");
  if (req.goals.empty()) throw InputError("--goal: at least one goal is required");
  if (req.complete && req.mix != BoundaryMix::Dirichlet)
    throw InputError(
        "--complete: needs --bc dirichlet (a Neumann dead end is flat: one code over the pocket; "
        "docs/chip-driver.md, \"A complete field through the chip\")");
  if (req.complete && req.validity)
    throw InputError(
        "--validity: not with --complete (the protocol resolves every reachable cell: its "
        "validity is in the output)");
  ChipPlanSetup s;
  const Grid map = downscale_any_blocked(req.map, req.scale);
  Planner& pl = s.planner;
  pl.set_grid(map);
  std::vector<Coord> goals;
  for (const auto& g : req.goals) goals.push_back(downscale_coord(g, req.scale));
  s.warnings = pl.set_goals(goals);
  pl.set_boundary(req.mix, req.k);
  for (Coord st : req.starts) {
    if (static_cast<int>(st.size()) != pl.grid().dims())
      throw InputError("--start " + format_coord(st) + ": has " + std::to_string(st.size()) +
                       " coordinates, the grid has " + std::to_string(pl.grid().dims()) + " axes");
    if (!req.map.shape().contains(st))
      throw InputError("--start " + format_coord(st) + ": outside the grid " + req.map.shape().to_string());
    st = downscale_coord(st, req.scale);
    if (is_blocked(pl.grid().at(st)))
      throw InputError("--start: scaled start " + format_coord(st) + " is in an obstacle of the " +
                       (req.scale > 1 ? "downscaled " : "") + "map");
    s.scaled_starts.push_back(std::move(st));
  }
  s.request = std::move(req);
  return s;
}

ChipPlanResponse plan_on_chip(ChipFieldSource& src, ChipPlanSetup& s) {
  Planner& pl = s.planner;
  const ChipPlanRequest& req = s.request;
  check_fits_array(pl.grid(), src.driver().info().width, src.driver().info().height, "--map");
  const unsigned bits = src.driver().info().adc_bits;
  ChipPlanResponse out;
  const auto tf = SteadyClock::now();
  if (req.complete) {
    CompleteParams cp;
    cp.field = src.params();
    Grid g = pl.grid();
    g.set_obstacle_kind(CellKind::DirichletObstacle);
    out.complete = complete_field(src.driver(), g, cp);
    out.field_s = seconds_since(tf);
    const CompleteResult& cr = *out.complete;
    const GridShape& shape = g.shape();
    std::vector<Index> starts;
    for (const auto& st : s.scaled_starts) starts.push_back(shape.index(st));
    std::vector<CompleteDescent> unit;
    if (req.mode == ChipPathMode::Descent) {
      std::vector<Index> resolved;
      for (Index c : starts)
        if (cr.round_of_cell[static_cast<std::size_t>(c)] >= 0) resolved.push_back(c);
      unit = descend_complete(src.driver(), g, cr, cp, resolved);
    }
    std::size_t u = 0;
    for (const Index c : starts) {
      const auto q0 = SteadyClock::now();
      ChipPlanQuery q;
      PlanResult& r = q.result;
      r.reachable = pl.reachable(c);
      std::vector<Index> cells;
      if (cr.round_of_cell[static_cast<std::size_t>(c)] >= 0) {
        if (req.mode == ChipPathMode::Descent) {
          cells = unit[u].cells;
          q.unit_steps = unit[u++].unit_steps;
        } else {
          cells = cr.path(c);
        }
      }
      ChipDescentPath p;
      p.cells = cells;
      p.reached = !cells.empty();
      p.reason = p.reached ? "reached" : "no goal reachable: the protocol resolved no path from here";
      p.steps = cells.empty() ? 0 : static_cast<Index>(cells.size()) - 1;
      p.length_cells = static_cast<double>(p.steps);
      r.reached = p.reached;
      r.reason = p.reason;
      r.path = p.as_streamline(shape);
      q.chip_steps = p.steps;
      r.query_s = seconds_since(q0);
      out.queries.push_back(std::move(q));
    }
    for (auto& q : out.queries) q.field_guided = q.result.reached;
    for (const CompleteRound& rr : cr.rounds) out.settle_cycles.push_back(rr.settle_cycles);
    return out;
  }
  if (req.mode == ChipPathMode::Streamline) {
    pl.set_field(src.field(pl.grid(), req.mix, req.k));
    out.field_s = seconds_since(tf);
    const auto& rd = src.readouts();
    for (const auto& st : s.scaled_starts) {
      ChipPlanQuery q;
      q.result = pl.plan(st);
      const Index c = pl.grid().shape().index(st);
      const Index limit = src.params().plateau_search_cells;
      q.saturated = start_plateau_cells(pl.grid(), rd, req.mix, req.k, c, bits, limit) > limit;
      out.queries.push_back(std::move(q));
    }
    if (req.validity) out.validity = pl.validity();
  } else {
    const ChipReadout rd = src.settle_and_read(
        pl.grid(), req.mix == BoundaryMix::Neumann ? CellKind::NeumannObstacle : CellKind::DirichletObstacle);
    out.field_s = seconds_since(tf);
    for (const auto& st : s.scaled_starts) {
      const auto q0 = SteadyClock::now();
      const ChipDescentPath p = src.follow_descent(pl.grid(), rd, st);
      ChipPlanQuery q;
      PlanResult& r = q.result;
      r.reachable = pl.reachable(pl.grid().shape().index(st));
      r.reached = p.reached;
      r.reason = p.reason;
      r.escapes = p.escapes;
      r.path = p.as_streamline(pl.grid().shape());
      r.query_s = seconds_since(q0);
      q.saturated = p.saturated;
      out.queries.push_back(std::move(q));
    }
  }
  for (auto& q : out.queries) q.field_guided = q.result.reached && !q.saturated;
  for (const auto& rd : src.readouts()) out.settle_cycles.push_back(rd.settle_cycles);
  return out;
}

}  // namespace hfgrid
