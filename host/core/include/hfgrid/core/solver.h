// One interface for every digital Laplace solver: each takes the same system and returns the
// solution and a status. Non-convergence is reported, never silent.
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "hfgrid/core/laplace_system.h"

namespace hfgrid {

enum class SolveStatus {
  Converged,         ///< relative residual at or below the tolerance
  MaxIterations,     ///< the iteration limit came first
  Stagnated,         ///< the residual stopped decreasing (e.g. round-off floor above the tolerance)
  NumericalFailure,  ///< a factorisation failed or a value became NaN/inf
};

std::string_view to_string(SolveStatus status);

/// What a solve did. `operator bool` is true when it converged.
struct SolveReport {
  SolveStatus status = SolveStatus::NumericalFailure;
  std::string method;
  long iterations = 0;
  double residual = 0.0;  ///< final relative residual ||b - A u|| / ||b||
  double seconds = 0.0;   ///< wall time of the solve, seconds
  std::string reason;     ///< human-readable, e.g. "converged in 12 iterations"

  explicit operator bool() const { return status == SolveStatus::Converged; }
};

enum class Method { Cholmod, Jacobi, GaussSeidel, Sor, RedBlackSor, Multigrid };

/// Parses "cholmod|jacobi|gs|sor|rbsor|mg"; throws InputError naming `what` otherwise.
Method parse_method(const std::string& text, const std::string& what = "--method");
std::string_view to_string(Method method);

/// The one parameter struct of the digital solvers; the CLI and sweeps set fields by name.
struct SolverParams {
  double tol = 1e-10;  ///< stop at this relative residual (iterative methods)
  long max_iter = 0;   ///< iteration limit; 0 picks the method's default
  double omega = 1.8;  ///< SOR relaxation factor, 0 < omega < 2 (paper eq. 6)
  int threads = 0;     ///< OpenMP threads for the parallel kernels; 0 = the default
};

class Solver {
 public:
  virtual ~Solver() = default;
  virtual std::string_view name() const = 0;
  /// Solves system.a * u = system.b. On entry `u` is the warm start (resized and zeroed if its
  /// size does not match); on exit it holds the result, whatever the status.
  virtual SolveReport solve(const LaplaceSystem& system, Eigen::VectorXd& u) = 0;
};

/// Throws InputError on invalid parameters (omega outside (0, 2), tol <= 0, ...).
std::unique_ptr<Solver> make_solver(Method method, const SolverParams& params = {});

}  // namespace hfgrid
