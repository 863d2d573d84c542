// The DC operating point: the node voltages the array settles to.
//
// Linear model: the nodal equations G v = i_s are linear; one direct solve with KLU for small
// arrays, or from 4096 state nodes on the core's multigrid solver (multigrid_solver.h: aggregation
// K-cycle preconditioning flexible CG, OpenMP) on G as a weighted grid Laplacian, to a relative
// residual of 1e-12 (KLU's fill and work grow too fast on large grids: 4 s at 1024^2 for the
// previous FCG with a V-cycle, 33 s under load). MOSFET model:
// Newton's method on the nodal currents with KLU, started from the linear model's operating point, damped by
// a step limit (0.5 V, as SPICE limits junction voltages) and a backtracking line search on ||I||_2 (Dennis &
// Schnabel 1983, Numerical Methods for Unconstrained Optimization, §6.3). The symbolic analysis is done once,
// each iteration only refactorises (klu_l_refactor). When Newton fails (channels cut off inside the
// signal range at a low gate voltage), pseudo-transient continuation from the present state
// (backward Euler on the circuit itself with a growing step) reaches the operating point.
//
// Floating components (nodes with no conducting path to a supply, e.g. a Neumann-isolated
// node in the linear model) keep their charge: their DC voltage is the mean of their present
// voltages (every node has the same capacitance).
#include <klu.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "hfgrid/core/error.h"
#include "hfgrid/core/laplace_system.h"
#include "hfgrid/core/multigrid_solver.h"
#include "hfgrid/emulator/emulator.h"

namespace hfgrid::emulator {

namespace {

std::size_t uz(Index i) { return static_cast<std::size_t>(i); }

/// From this many state nodes on, the linear DC point is solved by multigrid (O(N)) rather than
/// KLU (whose fill on a 2-D grid grows as N log N and its work faster).
constexpr Index kMultigridDcNodes = 4096;
/// Relative residual ||i_s - G v|| / ||i_s|| of the multigrid DC solve.
constexpr double kMultigridDcTol = 1e-12;

/// The linear DC point of the anchored nodes by the core's multigrid: G (scaled by the largest
/// diagonal to O(1) entries, so single precision represents it well) over the anchored nodes is a
/// symmetric, diagonally dominant M-matrix on the grid stencil, i.e. a LaplaceSystem whose clamp
/// terms are the ring channels and switches. Floating nodes are not unknowns (no conductance joins
/// them to anchored nodes). `v` holds the floating nodes' voltages on entry and every node's on exit.
void multigrid_dc(const Network& net, const std::vector<char>& anchored, const std::vector<double>& jac,
                  const std::vector<double>& i_supply_amp, std::vector<double>& v) {
  const Index ns = net.states();
  LaplaceSystem sys;
  sys.shape = net.shape();
  sys.unknown_of_cell.assign(uz(net.shape().size()), -1);
  std::vector<Index> unknown_of_state(uz(ns), -1);
  for (Index s = 0; s < ns; ++s)
    if (anchored[uz(s)]) {
      unknown_of_state[uz(s)] = sys.unknowns();
      sys.unknown_of_cell[uz(net.cell_of_state(s))] = sys.unknowns();
      sys.cell_of_unknown.push_back(net.cell_of_state(s));  // ascending: states are in cell order
    }
  const Index nu = sys.unknowns();
  if (nu == 0) return;
  const auto& cp = net.col_ptr();
  const auto& ri = net.row_idx();
  double gmax = 0.0;
  for (Index s = 0; s < ns; ++s)
    for (std::int64_t k = cp[uz(s)]; k < cp[uz(s) + 1]; ++k)
      if (ri[uz(k)] == s) gmax = std::max(gmax, -jac[uz(k)]);
  if (!(gmax > 0.0)) throw Error("DC operating point: the nodal matrix has no positive diagonal");
  // The CSC of G over the unknowns, written directly (the network's columns are sorted, and
  // unknowns keep the states' order).
  sys.a.resize(static_cast<int>(nu), static_cast<int>(nu));
  sys.a.resizeNonZeros(static_cast<Eigen::Index>(net.nnz()));
  sys.b.resize(nu);
  int* outer = sys.a.outerIndexPtr();
  int* inner = sys.a.innerIndexPtr();
  double* val = sys.a.valuePtr();
  int nz = 0;
  for (Index s = 0; s < ns; ++s) {
    const Index j = unknown_of_state[uz(s)];
    if (j < 0) continue;
    outer[j] = nz;
    sys.b[j] = i_supply_amp[uz(s)] / gmax;
    for (std::int64_t k = cp[uz(s)]; k < cp[uz(s) + 1]; ++k) {
      const Index i = unknown_of_state[uz(ri[uz(k)])];
      if (i < 0 || jac[uz(k)] == 0.0) continue;
      inner[nz] = static_cast<int>(i);
      val[nz] = -jac[uz(k)] / gmax;
      ++nz;
    }
  }
  outer[nu] = nz;
  sys.a.resizeNonZeros(nz);
  MultigridParams mp;
  mp.tol = kMultigridDcTol;
  MultigridSolver mg(mp);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(nu);
  const SolveReport rep = mg.solve(sys, u);
  if (!rep)
    throw Error("DC operating point: multigrid did not reach a relative residual of 1e-12 (" + rep.reason +
                ")");
  for (Index s = 0; s < ns; ++s)
    if (unknown_of_state[uz(s)] >= 0) v[uz(s)] = u[unknown_of_state[uz(s)]];
}

/// KLU (Davis & Palamadai Natarajan 2010, ACM TOMS 37(3)) with 64-bit indices, RAII.
class Klu {
 public:
  Klu() { klu_l_defaults(&common_); }
  Klu(const Klu&) = delete;
  Klu& operator=(const Klu&) = delete;
  ~Klu() {
    if (num_) klu_l_free_numeric(&num_, &common_);
    if (sym_) klu_l_free_symbolic(&sym_, &common_);
  }
  /// Factorises the CSC matrix (analysis on the first call, refactorisation afterwards).
  void factor(std::int64_t n, const std::int64_t* ap, const std::int64_t* ai, const double* ax) {
    auto* p = const_cast<SuiteSparse_long*>(reinterpret_cast<const SuiteSparse_long*>(ap));
    auto* i = const_cast<SuiteSparse_long*>(reinterpret_cast<const SuiteSparse_long*>(ai));
    auto* x = const_cast<double*>(ax);
    if (!sym_) {
      sym_ = klu_l_analyze(n, p, i, &common_);
      if (!sym_)
        throw Error("DC operating point: klu_l_analyze failed (status " + std::to_string(common_.status) +
                    ")");
    }
    if (num_ && klu_l_refactor(p, i, x, sym_, num_, &common_) == 1 && common_.status == KLU_OK) {
      klu_l_rcond(sym_, num_, &common_);
      if (common_.rcond > 1e-14) return;
    }
    if (num_) klu_l_free_numeric(&num_, &common_);
    num_ = klu_l_factor(p, i, x, sym_, &common_);
    if (!num_ || common_.status != KLU_OK)
      throw Error("DC operating point: the nodal matrix is singular (klu_l_factor status " +
                  std::to_string(common_.status) + ")");
  }
  void solve(std::int64_t n, double* b) {
    if (!klu_l_solve(sym_, num_, n, 1, b, &common_)) throw Error("DC operating point: klu_l_solve failed");
  }

 private:
  klu_l_common common_{};
  klu_l_symbolic* sym_ = nullptr;
  klu_l_numeric* num_ = nullptr;
};

/// Replaces the rows of floating nodes by the identity (their voltage is fixed by charge).
void pin_rows(const Network& net, const std::vector<char>& anchored, std::vector<double>& jac) {
  const auto& cp = net.col_ptr();
  const auto& ri = net.row_idx();
  for (Index c = 0; c < net.states(); ++c)
    for (std::int64_t k = cp[uz(c)]; k < cp[uz(c) + 1]; ++k) {
      const Index r = ri[uz(k)];
      if (!anchored[uz(r)]) jac[uz(k)] = (r == c) ? 1.0 : 0.0;
    }
}

double inf_norm(const std::vector<double>& x) {
  double m = 0.0;
  for (double v : x) m = std::max(m, std::fabs(v));
  return m;
}
double two_norm(const std::vector<double>& x) {
  double s = 0.0;
  for (double v : x) s += v * v;
  return std::sqrt(s);
}

}  // namespace

std::vector<double> dc_operating_point(const Network& net, const std::vector<double>& v0, int* iterations) {
  const Index ns = net.states();
  if (static_cast<Index>(v0.size()) != ns) throw Error("dc_operating_point: state vector of the wrong size");
  std::vector<double> v = v0;
  if (iterations) *iterations = 0;
  if (ns == 0) return v;
  const std::vector<char> anchored = net.anchored();
  {  // floating components keep their charge
    Index k = 0;
    const std::vector<Index> comp = net.components(&k);
    std::vector<double> sum(uz(k), 0.0), cnt(uz(k), 0.0);
    for (Index s = 0; s < ns; ++s)
      if (!anchored[uz(s)]) sum[uz(comp[uz(s)])] += v[uz(s)], cnt[uz(comp[uz(s)])] += 1.0;
    for (Index s = 0; s < ns; ++s)
      if (!anchored[uz(s)]) v[uz(s)] = sum[uz(comp[uz(s)])] / cnt[uz(comp[uz(s)])];
  }
  const EmulatorParams& p = net.params();
  std::vector<double> f(uz(ns)), jac(uz(net.nnz()));
  auto residual = [&](const std::vector<double>& x, std::vector<double>& out) {
    net.currents(x.data(), out.data());
    for (Index s = 0; s < ns; ++s)
      if (!anchored[uz(s)]) out[uz(s)] = 0.0;
  };

  if (p.model == ChannelModel::Linear) {
    if (iterations) *iterations = 1;
    net.jacobian(v.data(), jac.data());
    if (ns >= std::min<Index>(p.krylov_min_nodes, kMultigridDcNodes)) {
      std::vector<double> x = v;
      for (Index s = 0; s < ns; ++s)
        if (anchored[uz(s)]) x[uz(s)] = 0.0;
      residual(x, f);  // supply currents into the anchored nodes with every anchored node at 0 V
      multigrid_dc(net, anchored, jac, f, v);
      return v;
    }
    residual(v, f);
    pin_rows(net, anchored, jac);
    Klu klu;
    klu.factor(ns, net.col_ptr().data(), net.row_idx().data(), jac.data());
    for (auto& x : f) x = -x;
    klu.solve(ns, f.data());
    for (Index s = 0; s < ns; ++s) v[uz(s)] += f[uz(s)];
    // One step of iterative refinement (the residual is linear, so this is Newton's 2nd step).
    residual(v, f);
    for (auto& x : f) x = -x;
    klu.solve(ns, f.data());
    for (Index s = 0; s < ns; ++s) v[uz(s)] += f[uz(s)];
    return v;
  }

  // MOSFET: start from the linear model's operating point (the same network, linearised).
  const std::vector<double> v_present = v;  // floating components averaged
  {
    EmulatorParams lp = p;
    lp.model = ChannelModel::Linear;
    lp.leakage = p.leakage;
    const Network lin(net.grid(), lp, net.w_um(), net.v_gate_volt(), net.v_high_volt());
    if (lin.states() == ns) {
      std::vector<double> vl = dc_operating_point(lin, v, nullptr);
      for (Index s = 0; s < ns; ++s)
        if (anchored[uz(s)]) v[uz(s)] = vl[uz(s)];
    }
  }
  Klu klu;
  std::vector<double> dx(uz(ns)), trial(uz(ns)), ftrial(uz(ns));
  int total_iterations = 0;
  const double step_limit_volt = 0.5;
  // Converged also when every node's current is at the level of rounding (1e-14 of one channel's
  // current at V_high): a node held by GMIN alone (its channels cut off) has a Jacobian of
  // ~1e-12 S, so rounding in its current moves Newton's step by more than 1e-10 V.
  const double i_tol_amp = 1e-14 * net.v_high_volt() / p.process.r_on_ohm;
  auto limited = [&](double dmax) { return std::min(1.0, step_limit_volt / std::max(dmax, 1e-300)); };
  // Damped Newton from x; true when the step fell below 1e-10 V (or the currents to i_tol_amp)
  // within max_it iterations.
  auto newton = [&](std::vector<double>& x, int max_it) {
    residual(x, f);
    double fnorm = two_norm(f);
    for (int it = 1; it <= max_it; ++it) {
      if (inf_norm(f) <= i_tol_amp) return true;
      if (iterations) *iterations = ++total_iterations;
      net.jacobian(x.data(), jac.data());
      pin_rows(net, anchored, jac);
      klu.factor(ns, net.col_ptr().data(), net.row_idx().data(), jac.data());
      for (Index s = 0; s < ns; ++s) dx[uz(s)] = -f[uz(s)];
      klu.solve(ns, dx.data());
      const double dmax = inf_norm(dx);
      if (!std::isfinite(dmax)) throw Error("DC operating point: Newton step is not finite");
      double alpha = limited(dmax);
      if (dmax < 1e-6) {  // the quadratic-convergence region: take the full step
        for (Index s = 0; s < ns; ++s) x[uz(s)] += dx[uz(s)];
        residual(x, f);
        fnorm = two_norm(f);
        if (dmax <= 1e-10) return true;
        continue;
      }
      for (int ls = 0; ls < 30; ++ls) {
        for (Index s = 0; s < ns; ++s) trial[uz(s)] = x[uz(s)] + alpha * dx[uz(s)];
        residual(trial, ftrial);
        if (two_norm(ftrial) <= (1.0 - 1e-4 * alpha) * fnorm) break;
        alpha *= 0.5;
      }
      // Without a decrease, the step is taken anyway (a plateau of the cutoff region).
      x.swap(trial);
      f.swap(ftrial);
      fnorm = two_norm(f);
    }
    return false;
  };
  if (newton(v, 200)) return v;

  // Fallback: pseudo-transient continuation (Kelley & Keyes, SIAM J. Numer. Anal. 35(2), 1998)
  // from the present state, i.e. backward Euler on the circuit's own C dv/dt = I(v), one Newton
  // iteration per pseudo step, with the step grown by the residual ratio (switched evolution
  // relaxation) until it is a Newton step. Plain Newton stalls where channels are cut off inside
  // the signal range (a low gate voltage: every channel whose lower terminal is above
  // V_gate - Vt is off, its node held by GMIN alone, so the Jacobian there is nearly singular and
  // each step overshoots); the pseudo time term C / dt keeps every step that of a passive circuit.
  std::vector<std::int64_t> diag(uz(ns), -1);
  for (Index c = 0; c < ns; ++c)
    for (std::int64_t k = net.col_ptr()[uz(c)]; k < net.col_ptr()[uz(c) + 1]; ++k)
      if (net.row_idx()[uz(k)] == c) diag[uz(c)] = k;
  const double c_farad = net.c_node_farad();
  const double rc_s = c_farad * p.process.r_on_ohm;
  std::vector<double> x = v_present;
  residual(x, f);
  double fnorm = two_norm(f);
  double dt = rc_s;
  bool quasi_steady = false;
  for (int k = 0; k < 2000 && !quasi_steady; ++k) {
    if (iterations) *iterations = ++total_iterations;
    net.jacobian(x.data(), jac.data());
    for (Index s = 0; s < ns; ++s)
      if (anchored[uz(s)] && diag[uz(s)] >= 0) jac[uz(diag[uz(s)])] -= c_farad / dt;
    pin_rows(net, anchored, jac);
    klu.factor(ns, net.col_ptr().data(), net.row_idx().data(), jac.data());
    for (Index s = 0; s < ns; ++s) dx[uz(s)] = -f[uz(s)];
    klu.solve(ns, dx.data());
    const double dmax = inf_norm(dx);
    if (!std::isfinite(dmax)) break;
    const double alpha = limited(dmax);
    for (Index s = 0; s < ns; ++s) x[uz(s)] += alpha * dx[uz(s)];
    residual(x, f);
    const double fnew = two_norm(f);
    // Switched evolution relaxation, at least doubling while the residual does not grow (at a
    // steady state the ratio stays 1, and dt has to reach a Newton step).
    dt *= fnew <= fnorm ? std::clamp(fnorm / std::max(fnew, 1e-300), 2.0, 10.0) : 0.5;
    fnorm = fnew;
    if (inf_norm(f) <= i_tol_amp) return x;
    quasi_steady = dmax <= 1e-6 && dt >= 1e6 * rc_s;
  }
  if (quasi_steady && newton(x, 50)) return x;
  char msg[320];
  std::snprintf(msg, sizeof msg,
                "DC operating point: Newton's method did not converge in 200 iterations, nor after "
                "pseudo-transient continuation (largest node current %.3g A); with the MOSFET model this "
                "happens when channels are cut off inside the signal range: V_gate (--v-gate) %g V",
                inf_norm(f), net.v_gate_volt());
  throw Error(msg);
}

}  // namespace hfgrid::emulator
