// Arm planning on the C-space through the harmonic planner (arm/plan.h).
#include "hfgrid/arm/plan.h"

#include <algorithm>
#include <cmath>

#include "hfgrid/core/error.h"
#include "hfgrid/core/stopwatch.h"

namespace hfgrid {

GoalConfig joint_goal(const ArmCSpace& cs, const std::vector<double>& goal_rad) {
  GoalConfig g{cs.cell_of(goal_rad, "--goal-joints"), goal_rad};
  for (std::size_t i = 0; i < g.q_rad.size(); ++i)
    if (cs.axes[i].range.full) g.q_rad[i] = wrap_angle(g.q_rad[i]);
  return g;
}

ArmPlanResult plan_arm(const ArmCSpace& cs, const std::vector<double>& start_rad,
                       const std::vector<GoalConfig>& goal_cells, const ArmPlanParams& params) {
  const auto t0 = SteadyClock::now();
  const Index start_cell = cs.cell_of(start_rad, "--start-joints");
  if (is_blocked(cs.grid[start_cell]))
    throw InputError(
        "--start-joints: the start configuration lies in a C-space cell marked occupied (the arm "
        "touches or may touch an obstacle within that cell; try a finer --cspace-res)");
  ArmPlanResult r;
  std::vector<Coord> goals;
  std::vector<const GoalConfig*> by_cell(static_cast<std::size_t>(cs.grid.size()), nullptr);
  for (const auto& g : goal_cells) {
    if (g.cell < 0 || g.cell >= cs.grid.size() || g.q_rad.size() != cs.axes.size())
      throw InputError("goal: a goal cell outside the C-space");
    if (is_blocked(cs.grid[g.cell])) {
      ++r.goal_cells_dropped;
      r.dropped_goal_cells.push_back(g.cell);
    } else {
      goals.push_back(cs.grid.shape().coord(g.cell));
      by_cell[static_cast<std::size_t>(g.cell)] = &g;
    }
  }
  if (goals.empty())
    throw InputError("goal: every goal configuration (" + std::to_string(goal_cells.size()) +
                     (goal_cells.size() == 1 ? " C-space cell" : " C-space cells") +
                     ") lies in a C-space obstacle (inaccessible)");
  r.goal_cells = static_cast<Index>(goals.size());

  Planner planner(PlannerParams{params.mix, params.k, params.streamline});
  planner.set_grid(cs.grid);
  planner.set_goals(goals);
  r.grid = planner.grid();
  const Coord sc = cs.grid.shape().coord(start_cell);
  r.joint_path.push_back(start_rad);
  for (std::size_t i = 0; i < start_rad.size(); ++i)
    if (cs.axes[i].range.full) r.joint_path.back()[i] = wrap_angle(start_rad[i]);
  if (!planner.reachable(start_cell)) {
    PlanResult pr = planner.plan(sc);  // the planner's reason (no field needed when unreachable)
    r.reachable = false;
    r.reason = pr.reason;
    r.plan_s = seconds_since(t0);
    return r;
  }
  planner.compute_field();
  r.field_s = planner.field_stats().seconds;
  const PlanResult pr = planner.plan(sc);
  r.reachable = pr.reachable;
  r.reached = pr.reached;
  r.reason = pr.reason;
  r.escapes = pr.escapes;
  for (Index i = 0; i < pr.path.size(); ++i) r.joint_path.push_back(cs.config(pr.path.point(i)));
  if (r.reached) {
    // The goal configuration of the goal cell the streamline ended in.
    const auto last = pr.path.point(pr.path.size() - 1);
    Coord c(last.size());
    for (std::size_t i = 0; i < last.size(); ++i) {
      Index v = static_cast<Index>(std::floor(last[i] + 0.5));
      const Index e = cs.axes[i].cells;
      if (cs.axes[i].range.full) v = ((v % e) + e) % e;
      c[i] = std::clamp<Index>(v, 0, e - 1);
    }
    const GoalConfig* g = by_cell[static_cast<std::size_t>(cs.grid.shape().index(c))];
    if (g == nullptr) throw Error("plan_arm: the streamline ended outside a goal cell");
    r.joint_path.push_back(g->q_rad);
  }
  r.plan_s = seconds_since(t0);
  return r;
}

std::vector<std::vector<double>> densify_joint_path(const std::vector<std::vector<double>>& path,
                                                    const std::vector<bool>& periodic, double step_rad) {
  std::vector<std::vector<double>> out;
  if (path.empty()) return out;
  out.push_back(path[0]);
  for (std::size_t i = 1; i < path.size(); ++i) {
    const auto& a = path[i - 1];
    const auto& b = path[i];
    std::vector<double> d(a.size());
    double m = 0;
    for (std::size_t j = 0; j < a.size(); ++j) {
      d[j] = b[j] - a[j];
      if (periodic[j]) d[j] = wrap_angle(d[j]);
      m = std::max(m, std::abs(d[j]));
    }
    const int steps = std::max(1, static_cast<int>(std::ceil(m / step_rad)));
    for (int s = 1; s <= steps; ++s) {
      std::vector<double> q(a.size());
      const double t = static_cast<double>(s) / steps;
      for (std::size_t j = 0; j < a.size(); ++j) {
        q[j] = a[j] + t * d[j];
        if (periodic[j]) q[j] = wrap_angle(q[j]);
      }
      out.push_back(std::move(q));
    }
  }
  return out;
}

}  // namespace hfgrid
