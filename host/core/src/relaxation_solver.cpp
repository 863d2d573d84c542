#include "hfgrid/core/relaxation_solver.h"

#include <cmath>
#include <limits>

#include "hfgrid/core/error.h"
#include "hfgrid/core/parallel_for.h"
#include "hfgrid/core/stopwatch.h"

namespace hfgrid {

namespace {

// Column i of the symmetric column-major matrix is row i.
struct RowView {
  const int* outer;
  const int* inner;
  const double* value;
};

// Below this many unknowns a parallel sweep costs more in thread start-up than it saves.
constexpr Index kParallelMin = 32768;

RowView rows_of(const SparseMatrix& a) { return {a.outerIndexPtr(), a.innerIndexPtr(), a.valuePtr()}; }

// Diagonal of A, and the sum of off-diagonal a_ij u_j, of row i.
inline void split_row(const RowView& m, Index i, const double* u, double& diag, double& off) {
  diag = 0.0;
  off = 0.0;
  for (int p = m.outer[i]; p < m.outer[i + 1]; ++p) {
    const int j = m.inner[p];
    if (j == i)
      diag = m.value[p];
    else
      off += m.value[p] * u[j];
  }
}

// Colour of each unknown for red-black ordering: the parity of its coordinate sum. Returns false
// if some link joins two unknowns of one colour (an odd periodic extent), in which case each
// colour is swept in order instead of in parallel.
bool red_black_colours(const LaplaceSystem& s, std::vector<Index>& red, std::vector<Index>& black) {
  bool valid = true;
  for (int a = 0; a < s.shape.dims(); ++a)
    if (s.shape.periodic(a) && s.shape.extent(a) % 2 == 1 && s.shape.extent(a) > 1) valid = false;
  for (Index i = 0; i < s.unknowns(); ++i) {
    const auto c = s.shape.coord(s.cell_of_unknown[static_cast<std::size_t>(i)]);
    Index sum = 0;
    for (auto x : c) sum += x;
    (sum % 2 == 0 ? red : black).push_back(i);
  }
  return valid;
}

}  // namespace

RelaxationSolver::RelaxationSolver(Relaxation kind, const SolverParams& params)
    : kind_(kind), params_(params) {
  if (!(params_.tol > 0.0) || !std::isfinite(params_.tol))
    throw InputError("--tol: must be a positive number, got " + std::to_string(params_.tol));
  if ((kind_ == Relaxation::Sor || kind_ == Relaxation::RedBlackSor) &&
      !(params_.omega > 0.0 && params_.omega < 2.0))
    throw InputError("--omega: SOR converges only for 0 < omega < 2, got " + std::to_string(params_.omega));
  if (params_.max_iter < 0) throw InputError("--max-iter: must be >= 0");
  if (params_.threads < 0) throw InputError("threads: must be >= 0 (0 = the OpenMP default)");
  if (params_.max_iter == 0) params_.max_iter = kDefaultMaxIterations;
}

std::string_view RelaxationSolver::name() const {
  switch (kind_) {
    case Relaxation::Jacobi: return "jacobi";
    case Relaxation::GaussSeidel: return "gs";
    case Relaxation::Sor: return "sor";
    case Relaxation::RedBlackSor: return "rbsor";
  }
  return "?";
}

SolveReport RelaxationSolver::solve(const LaplaceSystem& system, Eigen::VectorXd& u) {
  const auto t0 = SteadyClock::now();
  const Index m = system.unknowns();
  if (u.size() != m) u = Eigen::VectorXd::Zero(m);
  SolveReport r;
  r.method = std::string(name());
  const double bnorm = system.b.norm();
  const double scale = bnorm > 0.0 ? bnorm : 1.0;
  SparseMatrix own;  // the matrix of a system given as a stencil only (the sweeps read rows)
  if (!system.has_matrix()) own = stencil_matrix(system);
  const RowView rows = rows_of(system.has_matrix() ? system.a : own);
  // omega = 1 for Gauss-Seidel (eq. 5); the SOR update is u += omega (u_GS - u) (eq. 6).
  const double omega = (kind_ == Relaxation::Sor || kind_ == Relaxation::RedBlackSor) ? params_.omega : 1.0;

  std::vector<Index> red, black;
  [[maybe_unused]] bool rb_parallel = false;  // read by the omp if() clauses only
  if (kind_ == Relaxation::RedBlackSor) rb_parallel = red_black_colours(system, red, black);
  Eigen::VectorXd next;
  if (kind_ == Relaxation::Jacobi) next.resize(m);

  double best = std::numeric_limits<double>::infinity();
  long since_best = 0;
  auto finish = [&](SolveStatus status, std::string reason) {
    r.status = status;
    r.reason = std::move(reason);
    r.seconds = seconds_since(t0);
    return r;
  };
  // Records a residual check; returns true when the solve should stop.
  auto check = [&](double res, long iters) {
    r.residual = res;
    r.iterations = iters;
    if (!std::isfinite(res)) return true;
    if (res <= params_.tol) return true;
    if (res < best) {
      best = res;
      since_best = 0;
    } else if (++since_best >= kStagnationChecks) {
      return true;
    }
    return false;
  };
  auto verdict = [&]() {
    if (!std::isfinite(r.residual)) return finish(SolveStatus::NumericalFailure, "residual became NaN/inf");
    if (r.residual <= params_.tol)
      return finish(SolveStatus::Converged, "converged in " + std::to_string(r.iterations) + " iterations");
    if (since_best >= kStagnationChecks)
      return finish(SolveStatus::Stagnated, "residual stopped decreasing at " + std::to_string(r.residual));
    return finish(SolveStatus::MaxIterations, "not converged after " + std::to_string(r.iterations) +
                                                  " iterations (residual " + std::to_string(r.residual) +
                                                  ")");
  };

  if (m == 0 || check(relative_residual(system, u), 0)) return verdict();

  double* uu = u.data();
  const double* b = system.b.data();
  const int threads = params_.threads > 0 ? params_.threads : max_threads();  // the omp clauses' team
  if (m > kParallelMin && threads > 1) spread_team(threads);
  for (long it = 1; it <= params_.max_iter; ++it) {
    if (kind_ == Relaxation::Jacobi) {
      // eq. (4): every new value from the old ones. The residual of the old iterate comes free.
      double rr = 0.0;
      double* nn = next.data();
#pragma omp parallel for reduction(+ : rr) schedule(static) if (m > kParallelMin) num_threads(threads)
      for (Index i = 0; i < m; ++i) {
        double d, off;
        split_row(rows, i, uu, d, off);
        const double ri = b[i] - off - d * uu[i];
        rr += ri * ri;
        nn[i] = (b[i] - off) / d;
      }
      // Stop on the old iterate, whose residual this is; otherwise move to the new one.
      if (check(std::sqrt(rr) / scale, it - 1)) return verdict();
      u.swap(next);
      uu = u.data();
      if (it == params_.max_iter) {
        r.iterations = it;
        r.residual = relative_residual(system, u);
        if (r.residual <= params_.tol) return verdict();
      }
      continue;
    }
    if (kind_ == Relaxation::RedBlackSor) {
      for (const auto* colour : {&red, &black}) {
        const Index* idx = colour->data();
        const Index count = static_cast<Index>(colour->size());
        // In parallel only when no two cells of a colour are neighbours (see red_black_colours).
#pragma omp parallel for schedule(static) if (rb_parallel && count > kParallelMin) num_threads(threads)
        for (Index k = 0; k < count; ++k) {
          const Index i = idx[k];
          double d, off;
          split_row(rows, i, uu, d, off);
          uu[i] += omega * ((b[i] - off) / d - uu[i]);
        }
      }
    } else {
      // eqs. (5), (6): lexicographic order, new values used at once.
      for (Index i = 0; i < m; ++i) {
        double d, off;
        split_row(rows, i, uu, d, off);
        uu[i] += omega * ((b[i] - off) / d - uu[i]);
      }
    }
    if (it % kCheckInterval == 0 || it == params_.max_iter) {
      if (check(relative_residual(system, u), it)) return verdict();
    }
  }
  return verdict();
}

}  // namespace hfgrid
