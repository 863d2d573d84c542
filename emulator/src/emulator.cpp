// The emulator: CVODE (BDF, Hindmarsh et al. 2005, ACM TOMS 31(3)) on C dv/dt = I(v), with KLU
// on the analytic sparse Jacobian, or a Krylov method preconditioned by grid_preconditioner.h:
// preconditioned CG for the linear model (its Newton matrix I + (gamma/C) G is symmetric
// positive definite, the W-cycle a fixed SPD operator), flexible GMRES for the MOSFET model
// (its Jacobian is not symmetric).
#include "hfgrid/emulator/emulator.h"

#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <nvector/nvector_openmp.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunlinsol/sunlinsol_pcg.h>
#include <sunlinsol/sunlinsol_spfgmr.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <string>

#include "fast_vector_ops.h"
#include "grid_preconditioner.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/stopwatch.h"
#include "linear_stencil.h"
#include "parallel.h"
#include "stencil_system.h"
#include "sundials_handles.h"

namespace hfgrid::emulator {

static_assert(sizeof(sunindextype) == sizeof(std::int64_t),
              "SUNDIALS must use 64-bit indices (KLU runs as klu_l)");

namespace {
std::size_t uz(Index i) { return static_cast<std::size_t>(i); }
constexpr double kBoltzmannJoulePerKelvin = 1.380649e-23;  // CODATA 2018 (exact)
/// PCG iterations per linear solve before CVODE counts a convergence failure (SUNDIALS' default
/// is 5; the W-cycle needs about 2.4 per Newton iteration on average at 1024^2).
constexpr int kPcgMaxIterations = 50;
}  // namespace

struct Emulator::Impl {
  EmulatorParams params;
  double w_um = 0.0;
  double v_gate_volt = 0.0, v_high_volt = 0.0;
  std::unique_ptr<Network> net;

  detail::Context ctx;
  detail::Vector y;     // state voltages at time t (the output vector of CVode)
  detail::Vector work;  // scratch for dense output
  detail::Matrix a;
  detail::LinearSolver ls;
  detail::CvodeMem cvode;  // declared last: freed first
  bool krylov = false;
  bool fresh = false;  // CVODE's internal state continues from (t, y)
  double t = 0.0;
  double cv_rtol = 0.0, cv_atol_volt = 0.0;  // the tolerances CVODE has now

  std::vector<double> dc_state, dc_cells;
  bool dc_valid = false;
  bool quiescent = false;
  std::uint64_t samples = 0;
  EmulatorStats base;  // counters of integrator runs already re-initialised away

  // Krylov preconditioner for P = I - gamma J (see grid_preconditioner.h).
  detail::GridPreconditioner pc;
  bool pc_built = false;
  std::vector<double> jac_scratch;
  // Linear model on the Krylov path: the right-hand side and J v as a grid stencil.
  detail::LinearStencil stencil;
  bool use_stencil = false;
  int threads = 1;  // OpenMP threads of the Krylov path's kernels and vectors

  std::exception_ptr callback_error;

  Index ns() const { return net->states(); }
  double* yd() const { return N_VGetArrayPointer(y.get()); }

  // ---- callbacks: SUNDIALS' convention (0 ok, > 0 recoverable, < 0 fatal), never throwing ----
  static int rhs(sunrealtype, N_Vector yv, N_Vector ydot, void* ud) {
    auto* self = static_cast<Impl*>(ud);
    try {
      double* out = N_VGetArrayPointer(ydot);
      if (self->use_stencil) {
        self->stencil.rhs(N_VGetArrayPointer(yv), out);
        return 0;
      }
      self->net->currents(N_VGetArrayPointer(yv), out);
      const double inv_c = 1.0 / self->net->c_node_farad();
      const Index n = self->ns();
      for (Index i = 0; i < n; ++i) out[i] *= inv_c;
      return 0;
    } catch (...) {
      self->callback_error = std::current_exception();
      return -1;
    }
  }
  static int jac(sunrealtype, N_Vector yv, N_Vector, SUNMatrix jm, void* ud, N_Vector, N_Vector, N_Vector) {
    auto* self = static_cast<Impl*>(ud);
    try {
      const Network& nw = *self->net;
      // CVODE zeroes the matrix (pattern included) before each call: restore the pattern built once.
      std::memcpy(SUNSparseMatrix_IndexPointers(jm), nw.col_ptr().data(),
                  nw.col_ptr().size() * sizeof(sunindextype));
      std::memcpy(SUNSparseMatrix_IndexValues(jm), nw.row_idx().data(),
                  nw.row_idx().size() * sizeof(sunindextype));
      double* val = SUNSparseMatrix_Data(jm);
      nw.jacobian(N_VGetArrayPointer(yv), val);
      const double inv_c = 1.0 / nw.c_node_farad();
      for (std::int64_t k = 0; k < nw.nnz(); ++k) val[k] *= inv_c;
      return 0;
    } catch (...) {
      self->callback_error = std::current_exception();
      return -1;
    }
  }
  /// J v = -G v / C for the linear model (exact, no difference quotient).
  static int jtimes(N_Vector v, N_Vector jv, sunrealtype, N_Vector, N_Vector, void* ud, N_Vector) {
    auto* self = static_cast<Impl*>(ud);
    try {
      self->stencil.jv(N_VGetArrayPointer(v), N_VGetArrayPointer(jv));
      return 0;
    } catch (...) {
      self->callback_error = std::current_exception();
      return -1;
    }
  }
  static int psetup(sunrealtype, N_Vector yv, N_Vector, sunbooleantype jok, sunbooleantype* jcur,
                    sunrealtype gamma, void* ud) {
    auto* self = static_cast<Impl*>(ud);
    try {
      const Network& nw = *self->net;
      const bool linear = nw.params().model == ChannelModel::Linear;
      // The linear model's G is constant: its hierarchy is built once per network. The MOSFET
      // model's is rebuilt from the symmetrised Jacobian whenever CVODE asks for a fresh one.
      if (!self->pc_built && self->use_stencil) {
        self->pc.build(nw, self->stencil.g_values(), self->threads);
        self->pc_built = true;
        *jcur = SUNTRUE;
      } else if (!self->pc_built || (!linear && !jok)) {
        self->jac_scratch.resize(uz(nw.nnz()));
        nw.jacobian(N_VGetArrayPointer(yv), self->jac_scratch.data());
        const SparseMatrix g = detail::conductance_matrix(nw, self->jac_scratch.data(), !linear);
        if (g.nonZeros() != nw.nnz()) return -1;
        std::vector<double> gv(g.valuePtr(), g.valuePtr() + g.nonZeros());
        self->pc.build(nw, gv, self->threads);
        self->pc_built = true;
        *jcur = SUNTRUE;
      } else {
        *jcur = linear ? SUNTRUE : SUNFALSE;
      }
      self->pc.setup(gamma / nw.c_node_farad());  // P = I - gamma J = I + (gamma / C) G
      return 0;
    } catch (...) {
      self->callback_error = std::current_exception();
      return -1;
    }
  }
  static int psolve(sunrealtype, N_Vector, N_Vector, N_Vector r, N_Vector zv, sunrealtype, sunrealtype, int,
                    void* ud) {
    auto* self = static_cast<Impl*>(ud);
    try {
      self->pc.apply(N_VGetArrayPointer(r), N_VGetArrayPointer(zv));
      return 0;
    } catch (...) {
      self->callback_error = std::current_exception();
      return -1;
    }
  }

  /// CVODE's error weights (CVodeWFtolerances): w = 1 / (rtol |y| + atol), atol > 0.
  static int error_weights(N_Vector yv, N_Vector w, void* ud) {
    const auto* self = static_cast<const Impl*>(ud);
    if (!(self->cv_atol_volt > 0.0)) return -1;
    N_VAbs(yv, w);
    N_VScale(self->cv_rtol, w, w);
    N_VAddConst(w, self->cv_atol_volt, w);
    N_VInv(w, w);
    return 0;
  }

  void rethrow_callback() {
    if (callback_error) {
      auto e = std::exchange(callback_error, nullptr);
      std::rethrow_exception(e);
    }
  }
  void cv(int flag, const char* call) {
    rethrow_callback();
    detail::check(flag, call);
  }

  void harvest_stats() {
    if (!cvode) return;
    long v = 0;
    CVodeGetNumSteps(cvode.get(), &v), base.steps += v;
    CVodeGetNumRhsEvals(cvode.get(), &v), base.rhs_evals += v;
    CVodeGetNumLinSolvSetups(cvode.get(), &v), base.lin_setups += v;
    if (krylov) {
      CVodeGetNumLinIters(cvode.get(), &v), base.lin_iters += v;
      CVodeGetNumPrecEvals(cvode.get(), &v), base.jac_evals += v;
    } else {
      CVodeGetNumJacEvals(cvode.get(), &v), base.jac_evals += v;
    }
  }

  /// (Re)builds the integrator on the present network from state voltages `v`. `same_states`:
  /// the state set (and so the sparsity pattern) is unchanged, so CVodeReInit suffices.
  void build_integrator(const std::vector<double>& v, bool same_states) {
    const Index n = ns();
    if (n == 0) {
      use_stencil = false;
      harvest_stats();
      cvode.reset();
      ls.reset();
      a.reset();
      y.reset();
      work.reset();
      fresh = false;
      return;
    }
    if (same_states && cvode) {
      harvest_stats();
      if (use_stencil) stencil.build(*net, threads);  // new conductances, same pattern
      std::memcpy(yd(), v.data(), uz(n) * sizeof(double));
      cv(CVodeReInit(cvode.get(), t, y.get()), "CVodeReInit");
      base.reinits += 1;
      pc_built = false;
      fresh = true;
      return;
    }
    harvest_stats();
    if (cvode) base.reinits += 1;
    cvode.reset();
    pc_built = false;
    const bool want_krylov =
        params.linear_solver == EmulatorParams::LinearSolver::Krylov ||
        (params.linear_solver == EmulatorParams::LinearSolver::Auto && n >= params.krylov_min_nodes);
    const bool linear = net->params().model == ChannelModel::Linear;
    threads = !want_krylov ? 1 : params.threads > 0 ? params.threads : detail::auto_threads(n);
    use_stencil = want_krylov && linear;
    if (use_stencil) stencil.build(*net, threads);
    // context -> vectors -> integrator -> sparse matrix -> linear solver -> Jacobian
    if (!ctx) ctx = detail::make_context();
    auto new_vector = [&]() {
      // OpenMP vectors for CVODE's own vector operations on large arrays (memory-bound sums,
      // norms and linear combinations are a third of a step's time at 1024^2).
      return threads > 1
                 ? detail::Vector(detail::check_ptr(N_VNew_OpenMP(n, threads, ctx.get()), "N_VNew_OpenMP"))
                 : detail::Vector(detail::check_ptr(N_VNew_Serial(n, ctx.get()), "N_VNew_Serial"));
    };
    y = new_vector();
    work = new_vector();
    detail::install_fast_reductions(y.get());
    std::memcpy(yd(), v.data(), uz(n) * sizeof(double));
    cvode = detail::CvodeMem(detail::check_ptr(CVodeCreate(CV_BDF, ctx.get()), "CVodeCreate"));
    cv(CVodeInit(cvode.get(), &Impl::rhs, t, y.get()), "CVodeInit");
    // The error weights 1 / (rtol |y| + atol) of CVodeSStolerances, from a function that reads
    // the present tolerances (a settle run tightens them mid-integration; calling
    // CVodeSStolerances after the first step leaves CVODE without its weight function's data).
    cv_rtol = params.rtol;
    cv_atol_volt = params.atol_volt;
    cv(CVodeWFtolerances(cvode.get(), &Impl::error_weights), "CVodeWFtolerances");
    cv(CVodeSetUserData(cvode.get(), this), "CVodeSetUserData");
    cv(CVodeSetMaxNumSteps(cvode.get(), -1), "CVodeSetMaxNumSteps");  // no limit: t_max caps the run
    if (!want_krylov) {
      detail::Matrix na(
          detail::check_ptr(SUNSparseMatrix(n, n, net->nnz(), CSC_MAT, ctx.get()), "SUNSparseMatrix"));
      std::memcpy(SUNSparseMatrix_IndexPointers(na.get()), net->col_ptr().data(),
                  net->col_ptr().size() * sizeof(sunindextype));
      std::memcpy(SUNSparseMatrix_IndexValues(na.get()), net->row_idx().data(),
                  net->row_idx().size() * sizeof(sunindextype));
      if (ls && !krylov) {
        // The topology changed: new pattern, new symbolic analysis; the solver object is kept.
        cv(SUNLinSol_KLUReInit(ls.get(), na.get(), net->nnz(), SUNKLU_REINIT_PARTIAL), "SUNLinSol_KLUReInit");
      } else {
        ls = detail::LinearSolver(
            detail::check_ptr(SUNLinSol_KLU(y.get(), na.get(), ctx.get()), "SUNLinSol_KLU"));
      }
      a = std::move(na);
      cv(CVodeSetLinearSolver(cvode.get(), ls.get(), a.get()), "CVodeSetLinearSolver");
      cv(CVodeSetJacFn(cvode.get(), &Impl::jac), "CVodeSetJacFn");
      krylov = false;
    } else if (linear) {
      // I - gamma J = I + (gamma / C) G is SPD (G a symmetric M-matrix, one C for every node), and
      // so is the W-cycle: plain CG. CVODE hands PCG its error weights as the residual scaling
      // (a norm only; CG itself runs on the unscaled system).
      a.reset();
      ls = detail::LinearSolver(detail::check_ptr(
          SUNLinSol_PCG(y.get(), SUN_PREC_LEFT, kPcgMaxIterations, ctx.get()), "SUNLinSol_PCG"));
      cv(CVodeSetLinearSolver(cvode.get(), ls.get(), nullptr), "CVodeSetLinearSolver");
      cv(CVodeSetPreconditioner(cvode.get(), &Impl::psetup, &Impl::psolve), "CVodeSetPreconditioner");
      cv(CVodeSetJacTimes(cvode.get(), nullptr, &Impl::jtimes), "CVodeSetJacTimes");
      krylov = true;
    } else {
      a.reset();
      ls = detail::LinearSolver(
          detail::check_ptr(SUNLinSol_SPFGMR(y.get(), SUN_PREC_RIGHT, 10, ctx.get()), "SUNLinSol_SPFGMR"));
      cv(CVodeSetLinearSolver(cvode.get(), ls.get(), nullptr), "CVodeSetLinearSolver");
      cv(CVodeSetPreconditioner(cvode.get(), &Impl::psetup, &Impl::psolve), "CVodeSetPreconditioner");
      krylov = true;
    }
    fresh = true;
  }

  std::vector<double> state_from_cells(const Network& nw, const std::vector<double>& cells) const {
    std::vector<double> v(uz(nw.states()));
    for (Index s = 0; s < nw.states(); ++s) v[uz(s)] = cells[uz(nw.cell_of_state(s))];
    return v;
  }

  std::vector<double> cell_voltages() const {
    const Index cells = net->shape().size();
    std::vector<double> out(uz(cells));
    const double* v = ns() > 0 ? yd() : nullptr;
    for (Index c = 0; c < cells; ++c) {
      const Index s = net->state_of_cell(c);
      out[uz(c)] = s >= 0 ? v[s] : net->clamp_voltage(c);
    }
    return out;
  }

  void ensure_dc() {
    if (dc_valid) return;
    const auto t0 = SteadyClock::now();
    std::vector<double> v(uz(ns()));
    if (ns() > 0) std::memcpy(v.data(), yd(), uz(ns()) * sizeof(double));
    dc_state = dc_operating_point(*net, v);
    dc_cells.resize(uz(net->shape().size()));
    for (Index c = 0; c < net->shape().size(); ++c) {
      const Index s = net->state_of_cell(c);
      dc_cells[uz(c)] = s >= 0 ? dc_state[uz(s)] : net->clamp_voltage(c);
    }
    dc_valid = true;
    base.dc_s += seconds_since(t0);
  }

  double max_err(const double* v) const { return detail::max_abs_diff(v, dc_state.data(), ns(), threads); }
  double l2_err(const double* v) const {
    double s2 = 0.0;
    for (Index s = 0; s < ns(); ++s) {
      const double d = v[s] - dc_state[uz(s)];
      s2 += d * d;
    }
    return std::sqrt(s2);
  }

  /// True when max |v - v_DC| <= tol now and stays so. Linear model: the nodal matrix G is an
  /// M-matrix with nonnegative row sums and every node has the same C, so exp(-G t / C) is
  /// nonnegative with row sums <= 1 and max|e| never grows (the discrete maximum principle of
  /// the heat equation): max|e| <= tol is the certificate. MOSFET model: the Jacobian's row sums
  /// may be positive (a node that is a drain), so max|e| is not provably monotone; the run goes
  /// on until max|e| <= tol / 4, a margin that the ngspice comparison shows to be ample.
  bool certified(double tol) const { return max_err(yd()) <= certified_level(tol); }
  /// The error the certificate needs: tol (linear model), tol / 4 (MOSFET model).
  double certified_level(double tol) const {
    return net->params().model == ChannelModel::Linear ? tol : 0.25 * tol;
  }

  /// CVODE's tolerances for a settle run to tol_volt: the user's, tightened so that the error
  /// weight rtol |v| + atol of every node is at most about e / 100 for the error level e the
  /// certificate needs (rtol V_high <= e / 100, atol <= e / 1000; the defaults 1e-5 and 1e-6 V
  /// are exactly that for the linear model at 1 mV and 1 V). With the defaults at a 14-bit
  /// tolerance (15 uV at 0.5 V) the weights were tol / 4 and the settling time came out 1.3%
  /// (KLU) to 5.5% (Krylov) late against rtol 1e-9; the MOSFET model's (KLU) 57% at 12 bits, and
  /// still 3.3% with e = tol instead of tol / 4 on a street map.
  void set_settle_tolerances(double tol_volt) {
    tol_volt = certified_level(tol_volt);
    const double v_high = std::max(v_high_volt, std::fabs(params.init_volt));
    const double rtol = v_high > 0.0 ? std::min(params.rtol, 0.01 * tol_volt / v_high) : params.rtol;
    set_tolerances(rtol, std::min(params.atol_volt, 1e-3 * tol_volt));
  }
  /// Takes effect at CVODE's next step (the weights are recomputed at every step).
  void set_tolerances(double rtol, double atol_volt) {
    cv_rtol = rtol;
    cv_atol_volt = atol_volt;
  }

  void ensure_fresh() {
    if (fresh || ns() == 0) return;
    cv(CVodeReInit(cvode.get(), t, y.get()), "CVodeReInit");
    base.reinits += 1;
    fresh = true;
  }

  /// After a change of network: rebuild with the per-cell voltages `cells` preserved.
  void adopt(std::unique_ptr<Network> nw, const std::vector<double>& cells) {
    const bool same = net && net->state_of_cell() == nw->state_of_cell();
    net = std::move(nw);
    build_integrator(state_from_cells(*net, cells), same);
    dc_valid = false;
    quiescent = false;
  }

  void check_quiescent() {
    ensure_dc();
    if (max_err(yd()) <= 0.1 * params.atol_volt) {
      // At the DC point within a tenth of the integration tolerance: snap to it and stop
      // integrating until something changes.
      std::memcpy(yd(), dc_state.data(), uz(ns()) * sizeof(double));
      quiescent = true;
      fresh = false;
    }
  }
};

Emulator::Emulator(const Grid& grid, const EmulatorParams& params) : impl_(std::make_unique<Impl>()) {
  validate(params);
  Impl& m = *impl_;
  m.params = params;
  m.v_gate_volt = params.process.v_gate_volt;
  m.v_high_volt = params.process.v_high_volt;
  m.w_um = channel_w_um(params.process, params.body_effect);
  auto net = std::make_unique<Network>(grid, params, m.w_um, m.v_gate_volt, m.v_high_volt);
  std::vector<double> cells(uz(grid.size()), params.init_volt);
  for (Index c = 0; c < grid.size(); ++c)
    if (is_clamped(grid[c])) cells[uz(c)] = net->clamp_voltage(c);  // a clamped node starts at its clamp
  m.adopt(std::move(net), cells);
}

Emulator::~Emulator() = default;
Emulator::Emulator(Emulator&&) noexcept = default;
Emulator& Emulator::operator=(Emulator&&) noexcept = default;

double Emulator::time_s() const { return impl_->t; }
bool Emulator::quiescent() const { return impl_->quiescent; }
const Network& Emulator::network() const { return *impl_->net; }
const EmulatorParams& Emulator::params() const { return impl_->params; }
const char* Emulator::linear_solver_name() const { return impl_->krylov ? "krylov" : "klu"; }

EmulatorStats Emulator::stats() const {
  Impl& m = *impl_;
  EmulatorStats s = m.base;
  if (m.cvode) {
    long v = 0;
    CVodeGetNumSteps(m.cvode.get(), &v), s.steps += v;
    CVodeGetNumRhsEvals(m.cvode.get(), &v), s.rhs_evals += v;
    CVodeGetNumLinSolvSetups(m.cvode.get(), &v), s.lin_setups += v;
    if (m.krylov) {
      CVodeGetNumLinIters(m.cvode.get(), &v), s.lin_iters += v;
      CVodeGetNumPrecEvals(m.cvode.get(), &v), s.jac_evals += v;
    } else {
      CVodeGetNumJacEvals(m.cvode.get(), &v), s.jac_evals += v;
    }
  }
  return s;
}

void Emulator::advance_to(double t_s) {
  Impl& m = *impl_;
  if (!std::isfinite(t_s)) throw InputError("advance_to: time must be finite");
  if (t_s < m.t)
    throw InputError("advance_to: time " + std::to_string(t_s) + " s is before the present time " +
                     std::to_string(m.t) + " s");
  if (t_s == m.t) return;
  if (m.ns() == 0 || m.quiescent) {
    m.t = t_s;
    return;
  }
  m.ensure_fresh();
  m.set_tolerances(m.params.rtol, m.params.atol_volt);
  double tret = m.t;
  m.cv(CVode(m.cvode.get(), t_s, m.y.get(), &tret, CV_NORMAL), "CVode");
  m.t = t_s;
  m.check_quiescent();
}

SettleResult Emulator::run_until_settled(double tol_volt, double t_max_s,
                                         const std::function<void(double, double)>& on_step) {
  Impl& m = *impl_;
  if (!(tol_volt > 0.0) || !std::isfinite(tol_volt))
    throw InputError("settle tolerance (--settle-tol): must be > 0");
  if (!(t_max_s > m.t) || !std::isfinite(t_max_s))
    throw InputError("t_max (--t-max): must be finite and after the present time");
  const auto w0 = SteadyClock::now();
  SettleResult r;
  r.t_start_s = m.t;
  const long steps0 = stats().steps;
  m.ensure_dc();
  auto finish = [&](bool settled) {
    m.set_tolerances(m.params.rtol, m.params.atol_volt);  // advance_to() integrates with the user's
    r.settled = settled;
    r.t_end_s = m.t;
    r.steps = stats().steps - steps0;
    r.max_error_volt = m.ns() > 0 ? m.max_err(m.yd()) : 0.0;
    r.wall_s = seconds_since(w0);
    return r;
  };
  if (m.ns() == 0) {
    r.settling_time_s = m.t;
    return finish(true);
  }
  double candidate = m.max_err(m.yd()) <= tol_volt ? m.t : std::numeric_limits<double>::quiet_NaN();
  if (m.quiescent || m.certified(tol_volt)) {
    r.settling_time_s = candidate;
    return finish(true);
  }
  m.ensure_fresh();
  m.set_settle_tolerances(tol_volt);
  double* work = N_VGetArrayPointer(m.work.get());
  for (;;) {
    double tret = m.t;
    m.cv(CVode(m.cvode.get(), t_max_s, m.y.get(), &tret, CV_ONE_STEP), "CVode");
    const double e = m.max_err(m.yd());
    if (on_step) on_step(tret, e);
    if (e > tol_volt) {
      candidate = std::numeric_limits<double>::quiet_NaN();
    } else if (std::isnan(candidate)) {
      // The error fell through tol during this step: bisect on CVODE's dense output.
      double hlast = 0.0;
      m.cv(CVodeGetLastStep(m.cvode.get(), &hlast), "CVodeGetLastStep");
      double lo = std::max(tret - hlast, m.t), hi = tret;
      for (int k = 0; k < 50 && hi - lo > 1e-12 * hi; ++k) {
        const double mid = 0.5 * (lo + hi);
        m.cv(CVodeGetDky(m.cvode.get(), mid, 0, m.work.get()), "CVodeGetDky");
        (m.max_err(work) > tol_volt ? lo : hi) = mid;
      }
      candidate = hi;
    }
    if (tret >= t_max_s) {
      if (tret > t_max_s) {  // stepped past the cap: report the state at t_max exactly
        m.cv(CVodeGetDky(m.cvode.get(), t_max_s, 0, m.y.get()), "CVodeGetDky");
        m.fresh = false;
      }
      m.t = t_max_s;
      const bool cert = m.certified(tol_volt);
      r.settling_time_s = cert ? candidate : t_max_s;
      return finish(cert);
    }
    m.t = tret;
    if (m.certified(tol_volt)) {
      r.settling_time_s = candidate;
      return finish(true);
    }
  }
}

void Emulator::reconfigure(const Grid& grid) {
  Impl& m = *impl_;
  if (!(grid.shape() == m.net->shape()))
    throw InputError("reconfigure: the grid's shape " + grid.shape().to_string() +
                     " differs from the array's " + m.net->shape().to_string());
  auto nw = std::make_unique<Network>(grid, m.params, m.w_um, m.v_gate_volt, m.v_high_volt);
  const std::vector<double> cells = m.cell_voltages();
  m.adopt(std::move(nw), cells);
}

void Emulator::set_gate_voltage(double v_gate_volt) {
  Impl& m = *impl_;
  auto nw = std::make_unique<Network>(m.net->grid(), m.params, m.w_um, v_gate_volt, m.v_high_volt);
  m.v_gate_volt = v_gate_volt;
  const std::vector<double> cells = m.cell_voltages();
  m.adopt(std::move(nw), cells);
}

void Emulator::set_v_high(double v_high_volt) {
  Impl& m = *impl_;
  auto nw = std::make_unique<Network>(m.net->grid(), m.params, m.w_um, m.v_gate_volt, v_high_volt);
  m.v_high_volt = v_high_volt;
  const std::vector<double> cells = m.cell_voltages();
  m.adopt(std::move(nw), cells);
}

std::vector<double> Emulator::voltages() const { return impl_->cell_voltages(); }

double Emulator::voltage(Index cell) const {
  const Impl& m = *impl_;
  if (cell < 0 || cell >= m.net->shape().size()) throw InputError("voltage: cell index out of range");
  const Index s = m.net->state_of_cell(cell);
  return s >= 0 ? m.yd()[s] : m.net->clamp_voltage(cell);
}

std::vector<double> Emulator::sample(std::uint64_t seed) {
  Impl& m = *impl_;
  std::vector<double> v = m.cell_voltages();
  // kT/C noise: the charge on a capacitor sampled through a resistive switch has variance
  // k T C, so the voltage sigma is sqrt(k T / C) (Johns & Martin 1997, Analog Integrated
  // Circuit Design, eq. (4.33); independent of the resistance).
  const double sigma =
      std::sqrt(kBoltzmannJoulePerKelvin * m.params.process.temperature_kelvin / m.net->c_node_farad());
  const std::uint64_t draw = seed ^ (0x9e3779b97f4a7c15ULL * ++m.samples);
  for (Index c = 0; c < m.net->shape().size(); ++c)
    if (m.net->state_of_cell(c) >= 0)
      v[uz(c)] += sigma * standard_normal(draw, static_cast<std::uint64_t>(c));
  return v;
}

const std::vector<double>& Emulator::dc_voltages() {
  impl_->ensure_dc();
  return impl_->dc_cells;
}

double Emulator::max_error_to_dc() {
  Impl& m = *impl_;
  m.ensure_dc();
  return m.ns() > 0 ? m.max_err(m.yd()) : 0.0;
}

}  // namespace hfgrid::emulator
