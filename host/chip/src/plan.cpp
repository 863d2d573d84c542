// Path queries through the chip (plan.h).
#include "hfgrid/chip/plan.h"

#include <chrono>

#include "hfgrid/chip/array_map.h"
#include "hfgrid/core/error.h"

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
  const auto tf = std::chrono::steady_clock::now();
  if (req.mode == ChipPathMode::Streamline) {
    pl.set_field(src.field(pl.grid(), req.mix, req.k));
    out.field_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - tf).count();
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
    out.field_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - tf).count();
    for (const auto& st : s.scaled_starts) {
      const auto q0 = std::chrono::steady_clock::now();
      const ChipDescentPath p = src.follow_descent(pl.grid(), rd, st);
      ChipPlanQuery q;
      PlanResult& r = q.result;
      r.reachable = pl.reachable(pl.grid().shape().index(st));
      r.reached = p.reached;
      r.reason = p.reason;
      r.escapes = p.escapes;
      r.path = p.as_streamline(pl.grid().shape());
      r.query_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - q0).count();
      q.saturated = p.saturated;
      out.queries.push_back(std::move(q));
    }
  }
  for (auto& q : out.queries) q.field_guided = q.result.reached && !q.saturated;
  for (const auto& rd : src.readouts()) out.settle_cycles.push_back(rd.settle_cycles);
  return out;
}

}  // namespace hfgrid
