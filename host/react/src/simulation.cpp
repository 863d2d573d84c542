#include "hfgrid/react/simulation.h"

#include <algorithm>
#include <cmath>

#include "hfgrid/core/error.h"
#include "hfgrid/core/field.h"
#include "hfgrid/core/grid_algorithms.h"
#include "hfgrid/core/laplace_system.h"
#include "hfgrid/core/solver.h"
#include "hfgrid/core/stopwatch.h"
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
    return fallback_direction(model, p, dir);
  }

  bool fallback_direction(const Grid& model, std::span<const double> p, std::span<double> dir) override {
    if (base_stale_) {
      base_ = PlanningField::compute(model, BoundaryMix::Dirichlet, 1.0);
      base_stale_ = false;
    }
    return base_.direction(p, dir) == DirectionStatus::Ok;
  }

  double cell_value(const Grid& model, Index cell) override {
    if (model[cell] == CellKind::Goal) return 1.0;
    const Index i = system_.unknown_of_cell[static_cast<std::size_t>(cell)];
    return i >= 0 ? u_[i] : 0.0;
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
  const auto t0 = SteadyClock::now();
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
  // Progress watchdog (ReactParams::progress_steps). A descent raises u at the effector's cell;
  // a limit cycle of the primary field (read-out plateaus, committed slides against the field)
  // does not. A watchdog episode follows the discrete ascent or the fallback field and ends only
  // when u rises strictly above its best: over the finitely many cell values of one model, and
  // the model changes finitely often (each change senses a new cell), the primary field's cycles
  // cannot recur without end. The fallback is the complete wide field of the model.
  long progress_limit = params.progress_steps;
  if (progress_limit <= 0)
    for (int a = 0; a < n; ++a) progress_limit = std::max(progress_limit, 4 * shape.extent(a));
  double best_u = -1.0;
  long since_progress = 0;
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
    const double here_u = field.cell_value(model, cell);
    if (here_u > best_u) {
      best_u = here_u;
      since_progress = 0;
    } else {
      ++since_progress;
    }
    bool fallback = false;
    const bool watchdog = since_progress > progress_limit;
    if (watchdog) {
      // The discrete ascent of the primary field's cell values: towards the centre of the free
      // neighbour whose u is highest and above the best so far (a step that ends the episode).
      // Interpolated directions cut the convex corners of obstacles (a Neumann read-out most of
      // all) and press into them; a move between cell centres cannot. Without such a neighbour,
      // the fallback field's direction: a neighbour merely above this cell could be a local
      // maximum of a quantised, mismatched read-out that the fallback then leaves again
      // (measured: a two-step cycle with Neumann cells, the MOSFET model and 8 bits).
      fallback = true;
      ++res.watchdog_steps;
      double best_nb = best_u;
      int best_a = -1, best_d = 0;
      for (int a = 0; a < n; ++a)
        for (int d = -1; d <= 1; d += 2) {
          const Index nb = shape.neighbor(cell, a, d);
          if (nb < 0 || is_blocked(model[nb])) continue;
          const double u_nb = field.cell_value(model, nb);
          if (u_nb > best_nb) {
            best_nb = u_nb;
            best_a = a;
            best_d = d;
          }
        }
      if (best_a >= 0) {
        const Coord hc = shape.coord(cell);
        double norm = 0.0;
        for (int a = 0; a < n; ++a) {
          double target = static_cast<double>(hc[static_cast<std::size_t>(a)]) + (a == best_a ? best_d : 0);
          double delta = target - p[static_cast<std::size_t>(a)];
          if (shape.periodic(a)) delta = std::remainder(delta, static_cast<double>(shape.extent(a)));
          g[static_cast<std::size_t>(a)] = delta;
          norm += delta * delta;
        }
        for (double& x : g) x /= std::sqrt(norm);
      } else if (!field.fallback_direction(model, p, g)) {
        std::fill(g.begin(), g.end(), 0.0);
      }
    }
    if (watchdog ? std::all_of(g.begin(), g.end(), [](double x) { return x == 0.0; })
                 : !field.direction(model, p, g, fallback)) {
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
    // Whether the effector stands at the face towards its (a, d) neighbour (within 0.01 cell).
    const auto at_face = [&](int a, int d) {
      const double off =
          p[static_cast<std::size_t>(a)] - static_cast<double>(cc[static_cast<std::size_t>(a)]);
      const double rel = shape.periodic(a) ? std::remainder(off, static_cast<double>(shape.extent(a))) : off;
      return d * rel >= 0.49;
    };
    std::fill(w.begin(), w.end(), 0.0);
    std::vector<std::pair<int, int>> pressed;
    bool changed = false;
    for (int a = 0; a < n; ++a)
      for (int d = -1; d <= 1; d += 2) {
        if (!at_face(a, d) || d * g[static_cast<std::size_t>(a)] <= 0.0) continue;
        const Index nb = shape.neighbor(cell, a, d);
        if (!true_blocked(nb)) continue;
        sense(nb, changed);
        w[static_cast<std::size_t>(a)] -= d;  // out of the obstacle
        pressed.emplace_back(a, d);
      }
    bool contact = !pressed.empty();

    // True when the effector stands at the face towards its (a, d) neighbour and the model knows
    // that neighbour is blocked: a second wall the slide runs into (a concave corner).
    const auto at_blocked_face = [&](int a, int d) {
      if (!at_face(a, d)) return false;
      const Index nb = shape.neighbor(cell, a, d);
      return nb < 0 || is_blocked(model[nb]);
    };
    const auto pushes_into_blocked_face = [&](const std::vector<double>& u) {
      for (int a = 0; a < n; ++a) {
        const double x = u[static_cast<std::size_t>(a)];
        if (x != 0.0 && at_blocked_face(a, x > 0.0 ? 1 : -1)) return true;
      }
      return false;
    };

    std::vector<double> v = g;
    if (params.controller == ReactController::Admittance && contact) {
      double wn = 0.0;
      for (double x : w) wn += x * x;
      for (double& x : w) x /= std::sqrt(wn);
      v = admittance_velocity(g, w, params.eps_eq);
      for (const auto& [a, d] : pressed)
        if (d * v[static_cast<std::size_t>(a)] > 0.0) v[static_cast<std::size_t>(a)] = 0.0;  // cannot enter
      // Commitment (hysteresis): while a contact episode lasts, keep the sliding sense chosen at
      // its start. On a wall met head-on the field's tangential component flips sign across the
      // symmetry line, and without this the effector would chatter about it. A committed sense
      // that runs into a second known wall (a concave corner) ends the episode's commitment.
      if (!last_tangent.empty()) {
        double along = 0.0;
        for (std::size_t i = 0; i < v.size(); ++i)
          if (w[i] == 0.0) along += v[i] * last_tangent[i];
        if (along < 0.0) {
          // Against the field's own sense the slide stays on the wall (no lift-off along w):
          // lifted off, the next free step would follow the field back into the wall, a limit
          // cycle of two steps (measured on the seeded family with Neumann obstacles).
          std::vector<double> flipped = v;
          for (std::size_t i = 0; i < v.size(); ++i) flipped[i] = w[i] == 0.0 ? -flipped[i] : 0.0;
          if (!pushes_into_blocked_face(flipped)) v = std::move(flipped);
        }
        if (pushes_into_blocked_face(last_tangent)) last_tangent.clear();
      }
      // The slide cannot enter a wall the effector already stands against.
      for (int a = 0; a < n; ++a) {
        double& x = v[static_cast<std::size_t>(a)];
        if (x != 0.0 && at_blocked_face(a, x > 0.0 ? 1 : -1)) x = 0.0;
      }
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
      best_u = -1.0;  // a new model, new values
      since_progress = 0;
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
  res.wall_s = seconds_since(t0);
  return res;
}

}  // namespace hfgrid
