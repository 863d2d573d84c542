// Aggregation multigrid (2^n boxes, Galerkin coarse stencils, K-cycle) preconditioning a flexible
// CG, matrix-free on the structured grid. See multigrid_solver.h for the method and its sources;
// the hierarchy and the cycle are in multigrid/ (hierarchy.h), this file is the outer solve.
#include "hfgrid/core/multigrid_solver.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <string>

#include "hfgrid/core/error.h"
#include "hfgrid/core/parallel_for.h"
#include "hfgrid/core/stopwatch.h"
#include "huge_pages.h"
#include "multigrid/hierarchy.h"

namespace hfgrid {

using multigrid::Buffer;
using multigrid::Hierarchy;
using multigrid::Level;
using multigrid::uz;

/// The hierarchy and the outer vectors, kept between solves.
struct MultigridWorkspace {
  explicit MultigridWorkspace(const MultigridParams& params) : hierarchy(params, 1) {}
  Hierarchy hierarchy;
  Buffer<double> xs, bs;
  Buffer<float> p, q;
};

namespace {

/// Threads for `threads = 0`: OpenMP's default, but one thread for grids below kAutoParallelCells
/// (the gain is small there) and on an oversubscribed machine (1-minute load average above twice
/// the processor count): every kernel ends in a barrier, and a barrier waits for a time slice of
/// each thread, which made two threads ten times slower than one in such conditions.
int default_threads(Index cells) {
  constexpr Index kAutoParallelCells = 262144;
  const int threads = max_threads();
  if (threads <= 1 || cells < kAutoParallelCells) return 1;
  double load[1] = {0.0};
  if (getloadavg(load, 1) == 1 && load[0] > 2.0 * num_procs()) return 1;
  return threads;
}

std::string in_iteration(long it) { return " in iteration " + std::to_string(it); }

void check_sizes(const LaplaceSystem& system) {
  const Index m = system.unknowns();
  const bool operator_given = system.has_matrix() || static_cast<Index>(system.diagonal.size()) == m;
  if (static_cast<Index>(system.unknown_of_cell.size()) != system.shape.size() || !operator_given ||
      static_cast<Index>(system.cell_of_unknown.size()) != m || system.b.size() != m)
    throw InputError("multigrid: the Laplace system's sizes do not match its grid " +
                     system.shape.to_string());
}

/// The outer flexible CG on the fine level: the solution and the true residual in double
/// precision, the Krylov vectors in single precision (half the memory traffic).
class OuterFcg {
 public:
  /// x: the solution over the grid's cells, or nullptr for the workspace's (filled by load()).
  OuterFcg(MultigridWorkspace& work, int threads, double* x = nullptr)
      : h_(work.hierarchy), f_(h_.fine()), threads_(threads), pf_(f_.cells >= kParallelCells) {
    if (!h_.fine_weights_exact()) {
      exact_op_.d = h_.fine_double().d.data();
      for (int a = 0; a < f_.n; ++a) exact_op_.w[uz(a)] = h_.fine_double().w[uz(a)].data();
    }
    const Index cells = f_.cells;
    if (x == nullptr) work.xs.resize(uz(cells));  // written by load()
    work.bs.resize(uz(cells));
    work.p.resize(uz(cells));
    work.q.resize(uz(cells));
    xp_ = x != nullptr ? x : work.xs.data();
    bp_ = work.bs.data();
    pp_ = work.p.data();
    qp_ = work.q.data();
    rf_ = f_.b.data();
    zf_ = f_.x.data();
  }

  /// x and b from the unknowns onto the grid's cells (0 on the other cells); x = 0 without `u`.
  void load(const LaplaceSystem& system, const Eigen::VectorXd* u) {
    const Index* uoc = system.unknown_of_cell.data();
    const double* uu = u != nullptr ? u->data() : nullptr;
    const double* sb = system.b.data();
    for_range(f_.cells, threads_, pf_, [&](Index c) {
      const Index j = uoc[c];
      xp_[c] = j >= 0 && uu != nullptr ? uu[j] : 0.0;
      bp_[c] = j >= 0 ? sb[j] : 0.0;
    });
  }
  /// u = x on the unknowns (in parallel as the other passes: a cold-started u is first touched
  /// here, so each thread also takes its share of the page faults).
  void store(const LaplaceSystem& system, Eigen::VectorXd& u) const {
    const Index* coc = system.cell_of_unknown.data();
    const double* xp = xp_;
    double* uu = u.data();
    for_blocks(system.unknowns(), threads_, pf_,
               [&](Index k0, Index k1) { multigrid::gather_line(uu + k0, xp, coc + k0, k1 - k0); });
  }

  /// x on the cells that are not unknowns (the inactive cells of the unit fine level): 1 on the
  /// goals of `kinds` and 0 on the others, as scatter_field gives the field (laplace_system.h), or
  /// 0 on all of them without `kinds` (a warm start given over every cell, before the iterations).
  void set_inactive(const CellKind* kinds) {
    double* xp = xp_;
    const float* d = f_.d.data();
    for_blocks(f_.cells, threads_, pf_, [&](Index k0, Index k1) {
      for (Index c = k0; c < k1; ++c)
        xp[c] = d[c] > 0.0f ? xp[c] : (kinds != nullptr && kinds[c] == CellKind::Goal ? 1.0 : 0.0);
    });
  }

  /// r = b - A x with the exact operator in double; returns ||b - A x||^2.
  double true_residual() {
    const double* xp = xp_;
    const double* bp = bp_;
    float* rf = rf_;
    auto run = [&](const auto& st) {
      return multigrid::sum_range<1>(f_.lines, threads_, pf_, [&](Index L, double* acc) {
        const Index base = L * f_.e0;
        if (f_.n <= 2 && f_.e0 > 1) {  // one loop (multigrid_parts.h, with_axis1_lines)
          const Index e0 = f_.e0;
          const double* xl = xp + base;
          double sum = 0.0;
          multigrid::with_axis1_lines(f_, L, [&](auto p, auto m, Index pb, Index mb) {
            constexpr bool kP = decltype(p)::value, kM = decltype(m)::value;
            auto row = [&](Index i, double nb) {
              const double r =
                  multigrid::keep(st, base + i, bp[base + i] - (double(st.diag(base + i)) * xl[i] - nb));
              rf[base + i] = static_cast<float>(r);
              return r * r;
            };
            auto off = [&](Index i) { return multigrid::axis1_at<kP, kM, double>(st, base, pb, mb, xp, i); };
            sum += row(0, off(0) + multigrid::axis0_at<double>(st, e0, base, xl, 0));
#pragma omp simd reduction(+ : sum)
            for (Index i = 1; i < e0 - 1; ++i)
              sum += row(i, off(i) + double(st.link(0, base + i)) * xl[i + 1] +
                                double(st.link(0, base + i - 1)) * xl[i - 1]);
            sum += row(e0 - 1, off(e0 - 1) + multigrid::axis0_at<double>(st, e0, base, xl, e0 - 1));
          });
          acc[0] += sum;
          return;
        }
        double* tmp = multigrid::scratch<double>(f_.e0);
        multigrid::offaxis_sum<double>(f_, st, L, xp, tmp);
        multigrid::add_axis0<double>(st, f_.e0, base, xp + base, tmp);
        for (Index i = 0; i < f_.e0; ++i)
          tmp[i] = multigrid::keep(st, base + i,
                                   bp[base + i] - (double(st.diag(base + i)) * xp[base + i] - tmp[i]));
        for (Index i = 0; i < f_.e0; ++i) rf[base + i] = static_cast<float>(tmp[i]);
        acc[0] += multigrid::dot_line(tmp, tmp, f_.e0);
      })[0];
    };
    if (!h_.fine_weights_exact()) return run(exact_op_);
    return multigrid::with_stencil(f_, run);
  }

  /// z = M r: one cycle of the hierarchy.
  void precondition() { h_.cycle(0, rf_, zf_); }

  /// The new search direction p and q = A p; returns {p.r, p.q}. FCG(1): p = z - (z.A p_old /
  /// p_old.A p_old) p_old (Notay 2000, eq. (2.4), m_max = 1), or p = z in the first iteration and
  /// where round-off makes the new direction collapse onto the old one (in a one-dimensional space
  /// it always does) or p.A p <= 0.
  std::array<double, 2> direction(bool first) {
    const Index cells = f_.cells;
    float* pp = pp_;
    const float* zf = zf_;
    const float* rf = rf_;
    const float* qp = qp_;
    bool fcg = !first;
    double pr = 0.0, pq = 0.0;
    for (;;) {
      double beta = 0.0;
      if (fcg) {
        const double zq = multigrid::sum_blocks<1>(cells, threads_, pf_, [&](Index k0, Index k1) {
          return std::array<double, 1>{multigrid::dot_line(zf + k0, qp + k0, k1 - k0)};
        })[0];
        beta = -zq / pq_prev_;
      }
      const auto betaf = static_cast<float>(beta);
      const auto dir = multigrid::sum_blocks<3>(cells, threads_, pf_, [&](Index k0, Index k1) {
        return fcg ? multigrid::direction_line<false>(pp + k0, zf + k0, rf + k0, betaf, k1 - k0)
                   : multigrid::direction_line<true>(pp + k0, zf + k0, rf + k0, betaf, k1 - k0);
      });
      if (fcg && !(dir[1] > 1e-12 * dir[2])) {
        fcg = false;
        continue;
      }
      pr = dir[0];
      pq = apply(pp_, qp_);
      if (fcg && !(pq > 0.0)) {
        fcg = false;
        continue;
      }
      break;
    }
    pq_prev_ = pq;
    return {pr, pq};
  }

  /// x += alpha p, r -= alpha q; returns ||r||^2 (the recursive residual).
  double step(double alpha) {
    double* xp = xp_;
    float* rf = rf_;
    const float* pp = pp_;
    const float* qp = qp_;
    return multigrid::sum_blocks<1>(f_.cells, threads_, pf_, [&](Index k0, Index k1) {
      return std::array<double, 1>{multigrid::step_line(xp + k0, rf + k0, pp + k0, qp + k0, alpha, k1 - k0)};
    })[0];
  }

 private:
  /// y = A x in single precision; returns x.y.
  double apply(const float* x, float* y) {
    return multigrid::with_stencil(f_, [&](const auto& st) {
      return multigrid::sum_range<1>(f_.lines, threads_, pf_, [&](Index L, double* acc) {
        acc[0] += multigrid::apply_line<float>(f_, st, L, x, y);
      })[0];
    });
  }

  Hierarchy& h_;
  Level& f_;
  int threads_;
  bool pf_;
  multigrid::DoubleView exact_op_{};
  double* xp_;
  double* bp_;
  float* pp_;
  float* qp_;
  float* rf_;  // the residual: the right-hand side of the cycle
  float* zf_;  // the preconditioned residual
  double pq_prev_ = 1.0;
};

/// The solve's report under construction: status, reason and the time since t0.
struct Report {
  SolveReport rep;
  SteadyClock::time_point t0;
  SolveReport finish(SolveStatus status, std::string reason) {
    rep.status = status;
    rep.reason = std::move(reason);
    rep.seconds = seconds_since(t0);
    return rep;
  }
};

/// The outer FCG from the loaded iterate: b - A x with ||b|| = bnorm. The recursive residual is
/// replaced by the true one whenever it has fallen by kReplace since the last replacement, and
/// before convergence is declared (the "reliable update" of van der Vorst & Ye, SIAM J. Sci.
/// Comput. 22 (2000) 1635). store() hands the iterate to the caller's u before every return.
template <class Store>
SolveReport iterate(OuterFcg& fcg, const MultigridParams& params, double bnorm, Report& out, Store&& store) {
  constexpr double kReplace = 1e-3;
  SolveReport& rep = out.rep;
  double rel = std::sqrt(fcg.true_residual()) / bnorm;
  rep.residual = rel;
  if (!std::isfinite(rel)) {
    store();
    return out.finish(SolveStatus::NumericalFailure, "the warm start is not finite");
  }
  if (rel <= params.tol) {
    store();
    return out.finish(SolveStatus::Converged, "the warm start already meets the tolerance");
  }
  // stop: u = the iterate, reported with its relative residual `rel`.
  auto stop = [&](SolveStatus status, std::string reason) {
    store();
    rep.residual = rel;
    return out.finish(status, std::move(reason));
  };
  auto true_rel = [&] { return std::sqrt(fcg.true_residual()) / bnorm; };

  double best = rel, rel_replaced = rel;
  long best_it = 0;
  for (long it = 1; it <= params.max_iter; ++it) {
    rep.iterations = it;
    fcg.precondition();
    const auto [pr, pq] = fcg.direction(it == 1);
    if (!std::isfinite(pq) || !std::isfinite(pr)) {
      store();
      return out.finish(SolveStatus::NumericalFailure, "a non-finite value appeared" + in_iteration(it));
    }
    if (!(pq > 0.0)) {
      rel = true_rel();
      return stop(SolveStatus::NumericalFailure, "CG breakdown (p.Ap <= 0)" + in_iteration(it));
    }
    rel = std::sqrt(fcg.step(pr / pq)) / bnorm;
    if (rel <= params.tol || rel <= kReplace * rel_replaced) {
      rel = true_rel();
      rel_replaced = rel;
      if (rel <= params.tol)
        return stop(SolveStatus::Converged, "converged in " + std::to_string(it) + " iterations");
    }
    if (!std::isfinite(rel)) {
      store();
      return out.finish(SolveStatus::NumericalFailure, "a non-finite value appeared" + in_iteration(it));
    }
    if (rel < 0.99 * best) {
      best = rel;
      best_it = it;
    } else if (it - best_it >= params.stagnation_window) {
      rel = true_rel();
      return stop(SolveStatus::Stagnated, "the residual stalled at " + std::to_string(rel) + " after " +
                                              std::to_string(it) + " iterations (no 1% gain in " +
                                              std::to_string(params.stagnation_window) + ")");
    }
  }
  rel = true_rel();
  if (rel <= params.tol) return stop(SolveStatus::Converged, "converged at the iteration limit");
  return stop(SolveStatus::MaxIterations, "not converged after " + std::to_string(params.max_iter) +
                                              " iterations (relative residual " + std::to_string(rel) + ")");
}

}  // namespace

MultigridSolver::~MultigridSolver() = default;

MultigridSolver::MultigridSolver(const MultigridParams& params) : params_(params) {
  if (!(params_.tol > 0.0) || !std::isfinite(params_.tol))
    throw InputError("--tol: must be a positive number, got " + std::to_string(params_.tol));
  if (params_.max_iter < 0) throw InputError("--max-iter: must be >= 0");
  if (params_.threads < 0) throw InputError("threads: must be >= 0");
  if (params_.pre_smooth < 0 || params_.post_smooth < 0 || params_.pre_smooth + params_.post_smooth == 0)
    throw InputError("multigrid: needs at least one smoothing sweep");
  if (params_.coarsest_cells < 1) throw InputError("multigrid: coarsest_cells must be >= 1");
  if (!(params_.max_split_boxes >= 0.0) || !(params_.max_split_boxes_noflux >= 0.0))
    throw InputError("multigrid: max_split_boxes and max_split_boxes_noflux must be >= 0");
  if (params_.noflux_direct_cells < 0) throw InputError("multigrid: noflux_direct_cells must be >= 0");
  if (params_.stagnation_window < 1) throw InputError("multigrid: stagnation_window must be >= 1");
}

SolveReport MultigridSolver::solve(const LaplaceSystem& system, Eigen::VectorXd& u) {
  Report out{{}, SteadyClock::now()};
  SolveReport& rep = out.rep;
  rep.method = "mg";
  check_sizes(system);
  const Index m = system.unknowns();
  // A u of another size is a cold start from 0: u is only sized here, its whole 2 MiB pages
  // marked for huge pages (huge_pages.h; they are first touched when the solution is stored),
  // and the iterate starts at 0 without reading u.
  const bool cold = u.size() != m;
  if (cold) {
    u.resize(m);
    detail::advise_huge_pages(u.data(), static_cast<std::size_t>(m) * sizeof(double));
  }
  last_levels_ = 0;
  last_setup_s_ = 0.0;
  const double bnorm = system.b.norm();
  if (m == 0) return out.finish(SolveStatus::Converged, "no unknowns");
  if (bnorm == 0.0) {  // A is nonsingular: the solution is 0
    u.setZero();
    return out.finish(SolveStatus::Converged, "zero right-hand side");
  }

  // Setup: the hierarchy of this system.
  const int threads = params_.threads > 0 ? params_.threads : default_threads(system.shape.size());
  if (!work_) work_ = std::make_unique<MultigridWorkspace>(params_);
  Hierarchy& h = work_->hierarchy;
  h.set_threads(threads);
  h.build(system);
  last_levels_ = h.levels();
  last_setup_s_ = seconds_since(out.t0);

  OuterFcg fcg(*work_, threads);
  fcg.load(system, cold ? nullptr : &u);
  return iterate(fcg, params_, bnorm, out, [&] { fcg.store(system, u); });
}

SolveReport MultigridSolver::solve(const Grid& grid, std::vector<double>& u) {
  Report out{{}, SteadyClock::now()};
  out.rep.method = "mg";
  const Index cells = grid.size();
  // A u of another size is a cold start from 0, sized here on huge pages (huge_pages.h); its
  // zero-fill is the iterate's start.
  const bool cold = u.size() != static_cast<std::size_t>(cells);
  if (cold) {
    u = std::vector<double>();
    u.reserve(static_cast<std::size_t>(cells));
    detail::advise_huge_pages(u.data(), static_cast<std::size_t>(cells) * sizeof(double));
    u.resize(static_cast<std::size_t>(cells));
  }
  last_levels_ = 0;
  last_setup_s_ = 0.0;
  const detail::Flow flow = detail::flowing_free_cells(grid);

  // Setup: the fine level and b straight from the cells, then the coarse levels.
  const int threads = params_.threads > 0 ? params_.threads : default_threads(cells);
  if (!work_) work_ = std::make_unique<MultigridWorkspace>(params_);
  Hierarchy& h = work_->hierarchy;
  h.set_threads(threads);
  work_->bs.resize(uz(cells));
  const Hierarchy::GridRhs rhs = h.build_fine(grid, flow, work_->bs.data());
  OuterFcg fcg(*work_, threads, u.data());
  const CellKind* kinds = grid.cells().data();
  const double bnorm = std::sqrt(rhs.bb);
  if (rhs.unknowns == 0 || bnorm == 0.0) {  // A is nonsingular: the solution is 0
    if (!cold) std::fill(u.begin(), u.end(), 0.0);
    fcg.set_inactive(kinds);
    return out.finish(SolveStatus::Converged, rhs.unknowns == 0 ? "no unknowns" : "zero right-hand side");
  }
  h.build_coarse();
  last_levels_ = h.levels();
  last_setup_s_ = seconds_since(out.t0);
  if (!cold) fcg.set_inactive(nullptr);
  return iterate(fcg, params_, bnorm, out, [&] { fcg.set_inactive(kinds); });
}

MultigridParams multigrid_params(const SolverParams& params) {
  MultigridParams mg;
  mg.tol = params.tol;
  if (params.max_iter < 0) throw InputError("--max-iter: must be >= 0");
  if (params.max_iter > 0) mg.max_iter = params.max_iter;
  mg.threads = params.threads;
  return mg;
}

std::unique_ptr<Solver> make_multigrid_solver(const SolverParams& params) {
  return std::make_unique<MultigridSolver>(multigrid_params(params));
}

}  // namespace hfgrid
