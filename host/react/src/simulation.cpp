#include "hfgrid/react/simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "hfgrid/core/error.h"
#include "hfgrid/core/field.h"
#include "hfgrid/core/grid_algorithms.h"
#include "hfgrid/core/laplace_system.h"
#include "hfgrid/core/solver.h"
#include "hfgrid/planner/planning_field.h"
#include "hfgrid/react/admittance.h"

namespace hfgrid {

ReactUpdate parse_react_update(const std::string& text, const std::string& what) {
  if (text == "none") return ReactUpdate::None;
  if (text == "jacobi") return ReactUpdate::Jacobi;
  if (text == "solver") return ReactUpdate::Solver;
  throw InputError(what + ": '" + text + "' is not one of none|jacobi|solver");
}

std::string_view to_string(ReactStatus status) {
  switch (status) {
    case ReactStatus::Reached: return "reached";
    case ReactStatus::BudgetExhausted: return "budget-exhausted";
    case ReactStatus::Enclosed: return "enclosed";
    case ReactStatus::Stalled: return "stalled";
  }
  return "invalid";
}

bool grid_connected(const Grid& grid, Index from, Index to) {
  if (is_blocked(grid[from]) || is_blocked(grid[to])) return false;
  return reachable_from(grid, std::span<const Index>(&from, 1))[static_cast<std::size_t>(to)] != 0;
}

namespace {

/// The model's relaxing double field u = 1 - phi (laplace_system.h) and the direction it gives.
class ModelField final : public ReactField {
 public:
  ModelField(const Grid& model, const ReactParams& params) : params_(params) {
    base_ = PlanningField::compute(model, BoundaryMix::Dirichlet, 1.0);
    system_ = assemble_laplace(model);
    u_ = Eigen::VectorXd::Zero(system_.unknowns());
    if (system_.unknowns() > 0) {
      auto chol = make_solver(Method::Cholmod);
      chol->solve(system_, u_);
    }
    if (params.update != ReactUpdate::None) {
      SolverParams sp;
      sp.tol = 1e-13;
      sp.max_iter = params.iters_per_step;
      relax_ = make_solver(params.update == ReactUpdate::Jacobi ? Method::Jacobi : Method::Multigrid, sp);
    }
    rebuild_live(model);
  }

  /// The model gained obstacles: re-assemble, carry u over cell by cell (warm start).
  void remodel(const Grid& model) override {
    const std::vector<double> cell_u = scatter_field(model, system_, u_);
    system_ = assemble_laplace(model);
    u_.resize(system_.unknowns());
    for (Index k = 0; k < system_.unknowns(); ++k)
      u_[k] = cell_u[static_cast<std::size_t>(system_.cell_of_unknown[static_cast<std::size_t>(k)])];
    converged_ = false;
    base_stale_ = true;
  }

  /// One control step's worth of relaxation.
  void relax(const Grid& model, std::span<const double> /*p*/) override {
    if (!relax_ || converged_ || system_.unknowns() == 0) return;
    const SolveReport rep = relax_->solve(system_, u_);
    converged_ = static_cast<bool>(rep);
    rebuild_live(model);
  }

  /// Unit descent direction at p: from the relaxing double field where it resolves one (its
  /// interpolated u is above the rounding floor kFloor), else from the wide-exponent field of the
  /// model, re-solved (planning_field.h) at most once per model change and only when asked for.
  /// With ReactUpdate::None the wide field of the known map is the only field. Returns false when
  /// no field gives a direction (a critical point).
  bool direction(const Grid& model, std::span<const double> p, std::span<double> dir,
                 bool& fallback) override {
    fallback = false;
    if (params_.update == ReactUpdate::None) return base_.direction(p, dir) == DirectionStatus::Ok;
    if (live_.interpolate(p).u.to_double() >= kFloor && live_.direction(p, dir) == DirectionStatus::Ok)
      return true;
    fallback = true;
    if (base_stale_) {
      base_ = PlanningField::compute(model, BoundaryMix::Dirichlet, 1.0);
      base_stale_ = false;
    }
    return base_.direction(p, dir) == DirectionStatus::Ok;
  }

  /// Below this u = 1 - phi a double solution is rounding noise: CHOLMOD, multigrid and Jacobi
  /// fields of a 48 x 48 map agree only to ~1e-14 absolute (measured), so 1e-10 keeps 4 digits.
  static constexpr double kFloor = 1e-10;

  std::vector<double> cell_values(const Grid& model) override { return scatter_field(model, system_, u_); }

 private:
  void rebuild_live(const Grid& model) {
    if (params_.update == ReactUpdate::None) return;
    const std::vector<double> cu = scatter_field(model, system_, u_);
    std::vector<Wide> w(cu.size());
    for (std::size_t i = 0; i < cu.size(); ++i) w[i] = Wide::from_double(cu[i]);
    live_ = PlanningField::from_values(model, std::move(w), false);
  }

  ReactParams params_;
  PlanningField base_, live_;
  LaplaceSystem system_;
  Eigen::VectorXd u_;
  std::unique_ptr<Solver> relax_;
  bool converged_ = true;
  bool base_stale_ = false;
};

void check_inputs(const Grid& truth, const Grid& known, const Coord& start, const Coord& goal,
                  const ReactParams& params, const std::string& tn, const std::string& kn) {
  if (!(truth.shape() == known.shape()))
    throw InputError(kn + ": grid " + known.shape().to_string() + " differs from " + tn + "'s " +
                     truth.shape().to_string() + " (the maps must have the same size and periodic axes)");
  for (Index i = 0; i < truth.size(); ++i)
    if (is_blocked(known[i]) && !is_blocked(truth[i]))
      throw InputError(kn + ": cell " + format_coord(truth.shape().coord(i)) +
                       " is an obstacle here but free in " + tn +
                       " (the model may only lack obstacles, not invent them)");
  const auto check_point = [&](const Coord& c, const std::string& what) {
    if (static_cast<int>(c.size()) != truth.dims())
      throw InputError(what + ": " + std::to_string(c.size()) + " coordinates for a " +
                       std::to_string(truth.dims()) + "-D grid");
    if (!truth.shape().contains(c))
      throw InputError(what + ": " + format_coord(c) + " is outside the grid " + truth.shape().to_string());
    if (is_blocked(truth.at(c))) throw InputError(what + ": " + format_coord(c) + " is an obstacle in " + tn);
  };
  check_point(start, "--start");
  check_point(goal, "--goal");
  if (!(params.step_cells > 0.0 && params.step_cells <= 0.5))
    throw InputError("step length: " + std::to_string(params.step_cells) + " cells is outside (0, 0.5]");
  if (params.iters_per_step < 1) throw InputError("--iters-per-step: must be >= 1");
  if (params.max_steps < 1) throw InputError("--max-steps: must be >= 1");
  if (!(params.eps_eq > 0.0)) throw InputError("eps_EQ: must be > 0");
}

}  // namespace

std::unique_ptr<ReactField> make_digital_react_field(const Grid& model, const ReactParams& params) {
  ReactParams p = params;
  p.field = nullptr;
  return std::make_unique<ModelField>(model, p);
}

ReactResult simulate_react(const Grid& truth, const Grid& known, const Coord& start, const Coord& goal,
                           const ReactParams& params, const std::string& truth_name,
                           const std::string& known_name) {
  const auto t0 = std::chrono::steady_clock::now();
  check_inputs(truth, known, start, goal, params, truth_name, known_name);
  const GridShape& shape = truth.shape();
  const int n = shape.dims();
  const Index goal_cell = shape.index(goal);

  Grid model = known;
  for (auto& c : model.cells())
    if (is_blocked(c) || c == CellKind::Goal)
      c = is_blocked(c) ? CellKind::DirichletObstacle : CellKind::Free;
  model[goal_cell] = CellKind::Goal;
  const std::unique_ptr<ReactField> field_ptr =
      params.field ? params.field(model, params) : make_digital_react_field(model, params);
  if (!field_ptr) throw Error("react: the field factory returned no field");
  ReactField& field = *field_ptr;

  ReactResult res;
  std::vector<double> p(start.begin(), start.end());
  const auto cell_of = [&](const std::vector<double>& q) {
    Coord c(static_cast<std::size_t>(n));
    for (int a = 0; a < n; ++a) {
      Index v = static_cast<Index>(std::llround(q[static_cast<std::size_t>(a)]));
      if (shape.periodic(a)) v = ((v % shape.extent(a)) + shape.extent(a)) % shape.extent(a);
      c[static_cast<std::size_t>(a)] = v;
    }
    return shape.index(c);
  };
  const auto true_blocked = [&](Index cell) { return cell < 0 || is_blocked(truth[cell]); };
  const auto sense = [&](Index cell, bool& changed) {
    if (cell < 0 || is_blocked(model[cell])) return;
    model[cell] = CellKind::DirichletObstacle;
    ++res.sensed_cells;
    changed = true;
  };
  const auto snapshot = [&](long step) {
    ReactFrame f;
    f.step = step;
    f.model = model;
    f.u = field.frame_values(model);
    for (const auto& q : res.path) f.trail.push_back({q[0], n > 1 ? q[1] : 0.0});
    res.frames.push_back(std::move(f));
  };
  res.path.push_back(p);

  long frame_every = params.frame_every;
  long stall = 0;
  long since_contact = 0;
  long contact_run = 0;
  bool no_direction = false;
  // Steps after the last felt contact during which the sliding sense is remembered (the
  // admittance term lifts the effector off the wall; it comes back within a few steps).
  constexpr long kContactMemorySteps = 8;
  std::vector<double> g(static_cast<std::size_t>(n)), w(static_cast<std::size_t>(n)), last_tangent;
  if (frame_every > 0) snapshot(0);
  res.status = ReactStatus::BudgetExhausted;
  for (long step = 1; step <= params.max_steps; ++step) {
    Index cell = cell_of(p);
    if (cell == goal_cell) {
      res.status = ReactStatus::Reached;
      break;
    }
    res.steps = step;
    field.relax(model, p);
    bool fallback = false;
    if (!field.direction(model, p, g, fallback)) {
      // No direction from either field (a critical point): the steepest model neighbour.
      std::fill(g.begin(), g.end(), 0.0);
      const std::vector<double> cu = field.cell_values(model);
      double best = cu[static_cast<std::size_t>(cell)];
      for (int a = 0; a < n; ++a)
        for (int d = -1; d <= 1; d += 2) {
          const Index nb = shape.neighbor(cell, a, d);
          if (nb >= 0 && !is_blocked(model[nb]) && cu[static_cast<std::size_t>(nb)] > best) {
            best = cu[static_cast<std::size_t>(nb)];
            std::fill(g.begin(), g.end(), 0.0);
            g[static_cast<std::size_t>(a)] = d;
          }
        }
      fallback = true;
    }
    if (fallback) ++res.fallback_directions;
    no_direction = std::all_of(g.begin(), g.end(), [](double x) { return x == 0.0; });

    // Contact normals of the faces the effector touches and the command presses into.
    const Coord cc = shape.coord(cell);
    std::fill(w.begin(), w.end(), 0.0);
    std::vector<std::pair<int, int>> pressed;
    bool changed = false;
    for (int a = 0; a < n; ++a) {
      const double off =
          p[static_cast<std::size_t>(a)] - static_cast<double>(cc[static_cast<std::size_t>(a)]);
      for (int d = -1; d <= 1; d += 2) {
        const double rel =
            shape.periodic(a) ? std::remainder(off, static_cast<double>(shape.extent(a))) : off;
        if (d * rel < 0.49 || d * g[static_cast<std::size_t>(a)] <= 0.0) continue;
        const Index nb = shape.neighbor(cell, a, d);
        if (!true_blocked(nb)) continue;
        sense(nb, changed);
        w[static_cast<std::size_t>(a)] -= d;  // out of the obstacle
        pressed.emplace_back(a, d);
      }
    }
    bool contact = !pressed.empty();

    std::vector<double> v = g;
    if (params.controller == ReactController::Admittance && contact) {
      double wn = 0.0;
      for (double x : w) wn += x * x;
      for (double& x : w) x /= std::sqrt(wn);
      v = admittance_velocity(g, w, params.eps_eq);
      for (const auto& [a, d] : pressed)
        if (d * v[static_cast<std::size_t>(a)] > 0.0) v[static_cast<std::size_t>(a)] = 0.0;  // cannot enter
      double vn = 0.0;
      for (double x : v) vn += x * x;
      if (vn < 1e-18) {
        // g is exactly opposite to the contact normal: (I - g g^T) w = 0. Break the symmetry: keep
        // the last sliding direction if it is still tangent and open, else the open unit move
        // (tangent first, then away from the contact) whose model value u is highest.
        const std::vector<double> cu = field.cell_values(model);
        double best = -1.0;
        for (int a = 0; a < n; ++a)
          for (int d = -1; d <= 1; d += 2) {
            const Index nb = shape.neighbor(cell, a, d);
            if (nb < 0 || is_blocked(model[nb])) continue;
            const bool tangent = w[static_cast<std::size_t>(a)] == 0.0;
            if (!tangent && d * w[static_cast<std::size_t>(a)] < 0.0) continue;
            double score = cu[static_cast<std::size_t>(nb)] + (tangent ? 2.0 : 0.0);
            if (!last_tangent.empty() && last_tangent[static_cast<std::size_t>(a)] * d > 0.0) score += 4.0;
            if (score > best) {
              best = score;
              std::fill(v.begin(), v.end(), 0.0);
              v[static_cast<std::size_t>(a)] = d;
            }
          }
      }
      // Commitment (hysteresis): while a contact episode lasts, keep the sliding sense chosen at
      // its start. On a wall met head-on the field's tangential component flips sign across the
      // symmetry line, and without this the effector would chatter about it.
      if (!last_tangent.empty()) {
        double along = 0.0;
        for (std::size_t i = 0; i < v.size(); ++i)
          if (w[i] == 0.0) along += v[i] * last_tangent[i];
        if (along < 0.0) {
          for (std::size_t i = 0; i < v.size(); ++i)
            if (w[i] == 0.0) v[i] = -v[i];
        }
      }
      vn = 0.0;
      for (double x : v) vn += x * x;
      if (vn > 0.0)
        for (double& x : v) x /= std::sqrt(vn);
      last_tangent = v;
      since_contact = 0;
    } else if (!contact && ++since_contact > kContactMemorySteps) {
      last_tangent.clear();
    }

    // Move one axis at a time, largest component first; a move into a true obstacle is refused.
    std::vector<int> order(static_cast<std::size_t>(n));
    for (int a = 0; a < n; ++a) order[static_cast<std::size_t>(a)] = a;
    std::sort(order.begin(), order.end(), [&](int x, int y) {
      return std::abs(v[static_cast<std::size_t>(x)]) > std::abs(v[static_cast<std::size_t>(y)]);
    });
    const std::vector<double> before = p;
    for (int a : order) {
      const double dv = params.step_cells * v[static_cast<std::size_t>(a)];
      if (dv == 0.0) continue;
      const Index here = cell_of(p);
      std::vector<double> q = p;
      q[static_cast<std::size_t>(a)] += dv;
      const Index there = cell_of(q);
      if (there != here) {
        const int d = dv > 0.0 ? 1 : -1;
        const Index nb = shape.neighbor(here, a, d);
        if (true_blocked(nb)) {
          sense(nb, changed);
          contact = true;
          const double centre = std::round(p[static_cast<std::size_t>(a)]);
          q[static_cast<std::size_t>(a)] = centre + d * 0.499;  // stop at the face
        }
      }
      if (shape.periodic(a)) {
        const double e = static_cast<double>(shape.extent(a));
        double& x = q[static_cast<std::size_t>(a)];
        if (x >= e - 0.5) x -= e;
        if (x < -0.5) x += e;
      }
      if (q != p) {
        double dl = std::abs(q[static_cast<std::size_t>(a)] - p[static_cast<std::size_t>(a)]);
        if (shape.periodic(a)) dl = std::min(dl, static_cast<double>(shape.extent(a)) - dl);
        res.path_length += dl;
        p = q;
        res.path.push_back(p);
      }
      if (true_blocked(cell_of(p))) res.entered_obstacle = true;
    }
    if (contact) {
      ++res.contacts;
      res.worst_contact_run = std::max(res.worst_contact_run, ++contact_run);
    } else {
      contact_run = 0;
    }
    if (p == before) {
      res.worst_stall_steps = std::max(res.worst_stall_steps, ++stall);
    } else {
      stall = 0;
    }
    if (changed) {
      if (params.update != ReactUpdate::None) field.remodel(model);
      if (!grid_connected(model, cell_of(p), goal_cell)) {
        res.status = ReactStatus::Enclosed;
        break;
      }
    }
    if (frame_every > 0 && step % frame_every == 0) {
      snapshot(step);
      if (res.frames.size() > params.max_frames) {
        std::vector<ReactFrame> kept;
        for (std::size_t i = 0; i < res.frames.size(); i += 2) kept.push_back(std::move(res.frames[i]));
        res.frames = std::move(kept);
        frame_every *= 2;
      }
    }
    if (stall >= params.stall_limit) {
      res.status = ReactStatus::Stalled;
      break;
    }
  }
  if (cell_of(p) == goal_cell) res.status = ReactStatus::Reached;
  res.reached = res.status == ReactStatus::Reached;
  if (frame_every > 0) snapshot(res.steps);
  res.final_model = model;
  res.final_field = res.frames.empty() ? field.frame_values(model) : res.frames.back().u;
  switch (res.status) {
    case ReactStatus::Reached:
      res.reason = "reached the goal in " + std::to_string(res.steps) + " steps";
      break;
    case ReactStatus::BudgetExhausted:
      res.reason = "the step budget of " + std::to_string(params.max_steps) + " steps ran out";
      break;
    case ReactStatus::Enclosed:
      res.reason = "the sensed obstacles separate the effector from the goal: no path in the world as known";
      break;
    case ReactStatus::Stalled:
      res.reason = "stalled: no motion for " + std::to_string(params.stall_limit) + " steps (" +
                   (no_direction ? "no descent direction: the model's field is flat here"
                                 : "pressed against a contact") +
                   ")";
      break;
  }
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace hfgrid
