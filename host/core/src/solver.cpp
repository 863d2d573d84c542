#include "hfgrid/core/solver.h"

#include "hfgrid/core/cholmod_solver.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/relaxation_solver.h"

namespace hfgrid {

std::unique_ptr<Solver> make_multigrid_solver(const SolverParams& params);

std::string_view to_string(SolveStatus status) {
  switch (status) {
    case SolveStatus::Converged: return "converged";
    case SolveStatus::MaxIterations: return "max-iterations";
    case SolveStatus::Stagnated: return "stagnated";
    case SolveStatus::NumericalFailure: return "numerical-failure";
  }
  return "?";
}

namespace {
struct MethodName {
  Method method;
  std::string_view name;
};
constexpr MethodName kMethods[] = {{Method::Cholmod, "cholmod"},   {Method::Jacobi, "jacobi"},
                                   {Method::GaussSeidel, "gs"},    {Method::Sor, "sor"},
                                   {Method::RedBlackSor, "rbsor"}, {Method::Multigrid, "mg"}};
}  // namespace

Method parse_method(const std::string& text, const std::string& what) {
  for (const auto& m : kMethods)
    if (m.name == text) return m.method;
  throw InputError(what + ": unknown method '" + text + "' (cholmod, jacobi, gs, sor, rbsor, mg)");
}

std::string_view to_string(Method method) {
  for (const auto& m : kMethods)
    if (m.method == method) return m.name;
  return "?";
}

std::unique_ptr<Solver> make_solver(Method method, const SolverParams& params) {
  switch (method) {
    case Method::Cholmod: return std::make_unique<CholmodSolver>();
    case Method::Jacobi: return std::make_unique<RelaxationSolver>(Relaxation::Jacobi, params);
    case Method::GaussSeidel: return std::make_unique<RelaxationSolver>(Relaxation::GaussSeidel, params);
    case Method::Sor: return std::make_unique<RelaxationSolver>(Relaxation::Sor, params);
    case Method::RedBlackSor: return std::make_unique<RelaxationSolver>(Relaxation::RedBlackSor, params);
    case Method::Multigrid: return make_multigrid_solver(params);
  }
  throw InputError("unknown solver method");
}

}  // namespace hfgrid
