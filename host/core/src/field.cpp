#include "hfgrid/core/field.h"

#include <cmath>

#include "hfgrid/core/error.h"
#include "hfgrid/core/multigrid_solver.h"

namespace hfgrid {

BoundaryMix parse_boundary_mix(const std::string& text, const std::string& what) {
  if (text == "dirichlet") return BoundaryMix::Dirichlet;
  if (text == "neumann") return BoundaryMix::Neumann;
  if (text == "mixed") return BoundaryMix::Mixed;
  if (text == "given") return BoundaryMix::Given;
  throw InputError(what + ": unknown boundary condition '" + text + "' (dirichlet, neumann, mixed, given)");
}

std::string_view to_string(BoundaryMix mix) {
  switch (mix) {
    case BoundaryMix::Dirichlet: return "dirichlet";
    case BoundaryMix::Neumann: return "neumann";
    case BoundaryMix::Mixed: return "mixed";
    case BoundaryMix::Given: return "given";
  }
  return "?";
}

std::vector<double> Field::phi_values() const {
  std::vector<double> p(u.size());
  for (std::size_t i = 0; i < u.size(); ++i) p[i] = 1.0 - u[i];
  return p;
}

std::size_t place_goals(Grid& grid, const std::vector<Coord>& goals, std::vector<std::string>& warnings) {
  std::size_t placed = 0;
  for (const auto& g : goals) {
    if (static_cast<int>(g.size()) != grid.dims())
      throw InputError("--goal " + format_coord(g) + ": has " + std::to_string(g.size()) +
                       " coordinates, the grid has " + std::to_string(grid.dims()) + " axes");
    if (!grid.shape().contains(g))
      throw InputError("--goal " + format_coord(g) + ": outside the grid " + grid.shape().to_string());
    const CellKind k = grid.at(g);
    if (k == CellKind::Free || k == CellKind::Goal) {
      grid.set(g, CellKind::Goal);
      ++placed;
    } else {
      warnings.push_back("goal " + format_coord(g) + " lies in a " + std::string(to_string(k)) +
                         " cell: dropped (inaccessible)");
    }
  }
  if (placed == 0 && grid.count(CellKind::Goal) == 0)
    throw InputError("--goal: no goal remains (every goal given lies in an obstacle)");
  return placed;
}

namespace {

// Solves with every obstacle of kind `obstacle` (Free: leave the grid's kinds as they are).
Field solve_one(const Grid& grid, CellKind obstacle, Method method, const SolverParams& params,
                SolveReport& total) {
  Grid g = grid;
  if (obstacle != CellKind::Free) g.set_obstacle_kind(obstacle);
  auto add = [&total](const SolveReport& rep) {
    total.method = rep.method;
    total.iterations += rep.iterations;
    total.seconds += rep.seconds;
    total.residual = std::max(total.residual, rep.residual);
    if (total.status == SolveStatus::Converged || !rep) {
      total.status = rep.status;
      total.reason = rep.reason;
    }
  };
  if (method == Method::Multigrid) {  // straight from the cells: no index maps, no scatter
    MultigridSolver mg(multigrid_params(params));
    Field f{g.shape(), {}};
    add(mg.solve(g, f.u));
    return f;
  }
  const LaplaceSystem sys = assemble_laplace(g);  // the direct and the relaxation solvers need the matrix
  auto solver = make_solver(method, params);
  Eigen::VectorXd u;
  add(solver->solve(sys, u));
  return Field{g.shape(), scatter_field(g, sys, u)};
}

}  // namespace

FieldResult compute_field(const Grid& grid, BoundaryMix mix, double k, Method method,
                          const SolverParams& params) {
  if (!(k >= 0.0 && k <= 1.0)) throw InputError("--k: must lie in [0, 1], got " + std::to_string(k));
  FieldResult res;
  res.free_cells = grid.count(CellKind::Free);
  res.report.status = SolveStatus::Converged;
  switch (mix) {
    case BoundaryMix::Dirichlet:
      res.field = solve_one(grid, CellKind::DirichletObstacle, method, params, res.report);
      break;
    case BoundaryMix::Neumann:
      res.field = solve_one(grid, CellKind::NeumannObstacle, method, params, res.report);
      break;
    case BoundaryMix::Mixed: {
      const Field d = solve_one(grid, CellKind::DirichletObstacle, method, params, res.report);
      const Field n = solve_one(grid, CellKind::NeumannObstacle, method, params, res.report);
      res.field = superpose(d, n, k);
      break;
    }
    case BoundaryMix::Given: res.field = solve_one(grid, CellKind::Free, method, params, res.report); break;
  }
  return res;
}

Field superpose(const Field& dirichlet, const Field& neumann, double k) {
  if (dirichlet.u.size() != neumann.u.size()) throw Error("superpose: fields of different sizes");
  Field f{dirichlet.shape, std::vector<double>(dirichlet.u.size())};
  // eq. (9): phi = k phi_D + (1 - k) phi_N, so 1 - phi = k (1 - phi_D) + (1 - k) (1 - phi_N).
  for (std::size_t i = 0; i < f.u.size(); ++i) f.u[i] = k * dirichlet.u[i] + (1.0 - k) * neumann.u[i];
  return f;
}

}  // namespace hfgrid
