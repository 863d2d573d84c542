// The analog emulator against independent references: CHOLMOD on the core's Laplace system,
// the analytic slowest mode of an empty grid, passivity, reconfiguration, and bad input.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <string>
#include <thread>

#include "expect_error.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/grid_algorithms.h"
#include "hfgrid/core/laplace_system.h"
#include "hfgrid/core/map_generator.h"
#include "hfgrid/core/map_io.h"
#include "hfgrid/core/npy.h"
#include "hfgrid/emulator/emulator.h"
#include "hfgrid/emulator/spice_export.h"
#include "network_dc.h"
#include "private_temp.h"
#include "pty_run.h"
#include "test_util.h"

namespace hfgrid::emulator {
namespace {

std::size_t uz(Index i) { return static_cast<std::size_t>(i); }

EmulatorParams linear_ideal() {
  EmulatorParams p;
  p.process = process_preset("2um");
  p.model = ChannelModel::Linear;
  p.ideal_clamps = true;
  return p;
}

/// phi = 1 - u from CHOLMOD on the core's system, over every cell (clamped and floating cells
/// as scatter_field puts them).
std::vector<double> cholmod_phi(const Grid& g) {
  const LaplaceSystem s = assemble_laplace(g);
  const Eigen::VectorXd u = test::cholmod_reference(s);
  const std::vector<double> uf = scatter_field(g, s, u);
  std::vector<double> phi(uf.size());
  for (std::size_t i = 0; i < uf.size(); ++i) phi[i] = 1.0 - uf[i];
  return phi;
}

void expect_matches_cholmod(const Grid& g, const char* what) {
  EmulatorParams p = linear_ideal();
  p.rtol = 1e-9;
  p.atol_volt = 1e-11;
  // Start every node at V_high: floating components and Neumann nodes keep that charge, which
  // is the potential 1 the foundation gives them (paper §3.2).
  p.init_volt = p.process.v_high_volt;
  Emulator emu(g, p);
  const SettleResult r = emu.run_until_settled(1e-8, 1.0);
  ASSERT_TRUE(r.settled) << what;
  const std::vector<double> v = emu.voltages();
  const std::vector<double> phi = cholmod_phi(g);
  double worst = 0.0;
  for (Index c = 0; c < g.size(); ++c)
    worst = std::max(worst, std::fabs(v[uz(c)] / p.process.v_high_volt - phi[uz(c)]));
  EXPECT_LE(worst, 1e-6) << what;
  // The DC operating point alone (KLU) is the same to round-off.
  const std::vector<double>& dc = emu.dc_voltages();
  double worst_dc = 0.0;
  for (Index c = 0; c < g.size(); ++c)
    worst_dc = std::max(worst_dc, std::fabs(dc[uz(c)] / p.process.v_high_volt - phi[uz(c)]));
  EXPECT_LE(worst_dc, 1e-10) << what;
}

TEST(EmulatorLinear, IdealClampsEqualCholmodDirichlet2D) {
  expect_matches_cholmod(test::random_grid({24, 19}, {false, false}, 0.2, 11, CellKind::DirichletObstacle, 3),
                         "2-D D");
}
TEST(EmulatorLinear, IdealClampsEqualCholmodNeumann2D) {
  expect_matches_cholmod(test::random_grid({24, 19}, {false, false}, 0.2, 12, CellKind::NeumannObstacle, 3),
                         "2-D N");
}
TEST(EmulatorLinear, IdealClampsEqualCholmodDirichlet3DPeriodic) {
  expect_matches_cholmod(
      test::random_grid({9, 8, 7}, {true, false, false}, 0.2, 13, CellKind::DirichletObstacle, 2), "3-D D");
}
TEST(EmulatorLinear, IdealClampsEqualCholmodNeumann3D) {
  expect_matches_cholmod(
      test::random_grid({9, 8, 7}, {false, false, false}, 0.25, 14, CellKind::NeumannObstacle, 2), "3-D N");
}

TEST(EmulatorLinear, KrylovPathMatchesCholmod) {
  const Grid g = test::random_grid({48, 40}, {false, false}, 0.2, 21, CellKind::DirichletObstacle, 3);
  EmulatorParams p = linear_ideal();
  p.linear_solver = EmulatorParams::LinearSolver::Krylov;
  p.krylov_min_nodes = 1;  // the DC point by multigrid as well
  p.init_volt = p.process.v_high_volt;
  p.rtol = 1e-8;
  p.atol_volt = 1e-10;
  Emulator emu(g, p);
  EXPECT_STREQ(emu.linear_solver_name(), "krylov");
  ASSERT_TRUE(emu.run_until_settled(1e-8, 1.0).settled);
  const std::vector<double> v = emu.voltages(), phi = cholmod_phi(g);
  for (Index c = 0; c < g.size(); ++c) ASSERT_NEAR(v[uz(c)] / p.process.v_high_volt, phi[uz(c)], 1e-6) << c;
}

// The multigrid DC path (from 4096 state nodes on) against CHOLMOD on the core's Laplace system
// (ideal clamps: v / V_high = phi), Dirichlet 2-D and Neumann 3-D with floating regions.
TEST(EmulatorDc, MultigridDcMatchesCholmod) {
  const Grid grids[] = {
      test::random_grid({96, 80}, {false, false}, 0.2, 41, CellKind::DirichletObstacle, 3),
      test::random_grid({20, 18, 16}, {false, true, false}, 0.25, 42, CellKind::NeumannObstacle, 2)};
  for (const Grid& g : grids) {
    EmulatorParams p = linear_ideal();
    p.init_volt = p.process.v_high_volt;  // floating regions keep V_high: phi = 1 there
    const Network net(g, p, channel_w_um(p.process, p.body_effect), p.process.v_gate_volt,
                      p.process.v_high_volt);
    ASSERT_GE(net.states(), 4096);
    std::vector<double> v0(uz(net.states()), p.init_volt);
    const std::vector<double> dc = dc_operating_point(net, v0);
    const std::vector<double> phi = cholmod_phi(g);
    double worst = 0.0;
    for (Index s = 0; s < net.states(); ++s)
      worst = std::max(worst, std::fabs(dc[uz(s)] / p.process.v_high_volt - phi[uz(net.cell_of_state(s))]));
    EXPECT_LE(worst, 1e-9) << g.shape().to_string();
  }
}

// The same with finite switches, Pelgrom mismatch and leakage (weighted links, clamp terms on the
// diagonal): CHOLMOD on the network's own G v = i_s, assembled from Network::jacobian/currents.
TEST(EmulatorDc, MultigridDcMatchesCholmodWithMismatchAndSwitches) {
  Grid g = test::random_grid({90, 70}, {false, false}, 0.15, 43, CellKind::DirichletObstacle, 4);
  for (Index c = 0; c < g.size(); c += 97)
    if (g[c] == CellKind::Free) g[c] = CellKind::NeumannObstacle;
  EmulatorParams p;
  p.mismatch_seed = 7;
  p.leakage = true;
  const Network net(g, p, channel_w_um(p.process, p.body_effect), p.process.v_gate_volt,
                    p.process.v_high_volt);
  const Index ns = net.states();
  ASSERT_GE(ns, 4096);
  std::vector<double> zero(uz(ns), 0.0), jac(uz(net.nnz())), i0(uz(ns));
  net.jacobian(zero.data(), jac.data());
  net.currents(zero.data(), i0.data());
  SparseMatrix gm(static_cast<int>(ns), static_cast<int>(ns));
  std::vector<Eigen::Triplet<double>> trip;
  for (Index c = 0; c < ns; ++c)
    for (std::int64_t k = net.col_ptr()[uz(c)]; k < net.col_ptr()[uz(c) + 1]; ++k)
      trip.emplace_back(static_cast<int>(net.row_idx()[uz(k)]), static_cast<int>(c), -jac[uz(k)] * 1e4);
  gm.setFromTriplets(trip.begin(), trip.end());
  Eigen::VectorXd b(ns);
  for (Index s = 0; s < ns; ++s) b[s] = i0[uz(s)] * 1e4;
  Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower> llt(gm);
  ASSERT_EQ(llt.info(), Eigen::Success);
  const Eigen::VectorXd ref = llt.solve(b);
  const std::vector<double> dc = dc_operating_point(net, zero);
  double worst = 0.0;
  for (Index s = 0; s < ns; ++s) worst = std::max(worst, std::fabs(dc[uz(s)] - ref[s]));
  EXPECT_LE(worst, 1e-9);
}

// The Krylov path of the linear model (PCG with the multigrid W-cycle, stencil right-hand side)
// against the KLU path on 64^2 obstacle maps with switches and mismatch: node voltages at matched
// times within 1e-6 V. The second map has a periodic axis of odd extent (no red-black colouring
// on the fine level: the lexicographic smoother).
TEST(EmulatorLinear, PcgPathMatchesKluOnObstacleMap) {
  const Grid grids[] = {test::random_grid({64, 64}, {false, false}, 0.2, 51, CellKind::DirichletObstacle, 3),
                        test::random_grid({63, 64}, {true, false}, 0.15, 52, CellKind::NeumannObstacle, 3)};
  for (const Grid& g : grids) {
    EmulatorParams p;
    p.mismatch_seed = 3;
    p.rtol = 1e-9;
    p.atol_volt = 1e-10;
    EmulatorParams pk = p;
    p.linear_solver = EmulatorParams::LinearSolver::Klu;
    pk.linear_solver = EmulatorParams::LinearSolver::Krylov;
    Emulator klu(g, p), kry(g, pk);
    ASSERT_STREQ(klu.linear_solver_name(), "klu");
    ASSERT_STREQ(kry.linear_solver_name(), "krylov");
    const double rc = p.process.r_on_ohm * p.process.c_node_farad;
    double worst = 0.0;
    for (double t : {2 * rc, 20 * rc, 200 * rc, 1000 * rc, 3000 * rc}) {
      klu.advance_to(t);
      kry.advance_to(t);
      const std::vector<double> a = klu.voltages(), b = kry.voltages();
      for (Index c = 0; c < g.size(); ++c) worst = std::max(worst, std::fabs(a[uz(c)] - b[uz(c)]));
    }
    EXPECT_LE(worst, 1e-6) << g.shape().to_string();
    EXPECT_GT(kry.stats().lin_iters, 0);
    std::printf("[ %s ] max |v_pcg - v_klu| = %.3g V over 5 times, %ld PCG iterations\n",
                g.shape().to_string().c_str(), worst, kry.stats().lin_iters);
  }
}

// A Neumann map with obstacles on the Krylov path (the automatic choice from 1024 state
// nodes) at 12- and 14-bit tolerances (half an LSB: 61 and 15 uV at 0.5 V), the configuration
// of chip-limits' not_settled rows (N = 96, random 20%, 65nm). The Neumann obstacle nodes and
// enclosed regions float; the W-cycle's coarse correction used to drift them by up to 7e-5 V, so
// the run reached t_max without certifying. Now it settles like the KLU path (settling time
// within 1%) and its voltages are within the tolerance of CHOLMOD's DC point.
TEST(EmulatorLinear, KrylovPathSettlesNeumannMapToFourteenBits) {
  Grid g = generate_random({96, 96}, 0.2, 1);
  g.set_obstacle_kind(CellKind::NeumannObstacle);
  g[48 + 96 * 48] = CellKind::Goal;
  EmulatorParams p;
  p.process = process_preset("65nm");
  EmulatorParams pk = p;
  p.linear_solver = EmulatorParams::LinearSolver::Klu;
  const Network net(g, p, channel_w_um(p.process, p.body_effect), p.process.v_gate_volt,
                    p.process.v_high_volt);
  ASSERT_GE(net.states(), pk.krylov_min_nodes);
  const std::vector<double> ref = test::cholmod_dc_from_zero(net);
  for (int bits : {12, 14}) {
    const double tol = p.process.v_high_volt / std::ldexp(1.0, bits + 1);
    Emulator kry(g, pk), klu(g, p);
    ASSERT_STREQ(kry.linear_solver_name(), "krylov");
    ASSERT_STREQ(klu.linear_solver_name(), "klu");
    const SettleResult rk = kry.run_until_settled(tol, 0.05), rl = klu.run_until_settled(tol, 0.05);
    ASSERT_TRUE(rl.settled) << bits << " bits, KLU";
    ASSERT_TRUE(rk.settled) << bits << " bits: max |v - v_DC| = " << rk.max_error_volt << " V at t_max";
    EXPECT_NEAR(rk.settling_time_s, rl.settling_time_s, 0.01 * rl.settling_time_s) << bits << " bits";
    const std::vector<double> v = kry.voltages(), dc = kry.dc_voltages();
    double worst = 0.0, worst_dc = 0.0;
    for (Index s = 0; s < net.states(); ++s) {
      const Index c = net.cell_of_state(s);
      worst = std::max(worst, std::fabs(v[uz(c)] - ref[uz(s)]));
      worst_dc = std::max(worst_dc, std::fabs(dc[uz(c)] - ref[uz(s)]));
    }
    EXPECT_LE(worst, tol) << bits << " bits";
    EXPECT_LE(worst_dc, 1e-9) << bits << " bits";  // the DC point itself was never the problem
    std::printf("[ %d bits ] settling %.6g s (Krylov) vs %.6g s (KLU), max |v - v_CHOLMOD| = %.3g V\n", bits,
                rk.settling_time_s, rl.settling_time_s, worst);
  }
}

// The threaded Krylov path (OpenMP kernels, vectors and preconditioner levels of >= 2^16 cells)
// against the single-threaded one on a 256^2 map with obstacles: the same voltages at matched
// times (only the order of the reductions differs).
TEST(EmulatorLinear, ThreadedKrylovPathMatchesSerial) {
  // On an oversubscribed machine two threads spin at every OpenMP barrier (the reason for the
  // automatic one-thread policy): the test would take minutes without testing anything more.
  double load[1] = {0.0};
  if (getloadavg(load, 1) == 1 && load[0] > 2.0 * std::thread::hardware_concurrency())
    GTEST_SKIP() << "load average " << load[0] << ": two threads would be oversubscribed";
  const Grid g = test::random_grid({256, 256}, {false, false}, 0.1, 71, CellKind::DirichletObstacle, 4);
  EmulatorParams p;
  p.mismatch_seed = 5;
  p.linear_solver = EmulatorParams::LinearSolver::Krylov;
  p.rtol = 1e-8;
  p.atol_volt = 1e-9;
  EmulatorParams p2 = p;
  p.threads = 1;
  p2.threads = 2;
  Emulator one(g, p), two(g, p2);
  const double rc = p.process.r_on_ohm * p.process.c_node_farad;
  double worst = 0.0;
  for (double t : {0.5 * rc, 2 * rc}) {
    one.advance_to(t);
    two.advance_to(t);
    const std::vector<double> a = one.voltages(), b = two.voltages();
    for (Index c = 0; c < g.size(); ++c) worst = std::max(worst, std::fabs(a[uz(c)] - b[uz(c)]));
  }
  EXPECT_LE(worst, 1e-7);
  // A race in the preconditioner would not change the voltages (CG still converges) but its
  // iteration count.
  const double it1 = static_cast<double>(one.stats().lin_iters),
               it2 = static_cast<double>(two.stats().lin_iters);
  EXPECT_NEAR(it2, it1, 0.1 * it1 + 2);
}

// The MOSFET model's Krylov path (flexible GMRES with the W-cycle on the symmetrised Jacobian)
// against its KLU path: node voltages at matched times within 1e-6 V.
TEST(EmulatorMosfet, KrylovPathMatchesKlu) {
  const Grid g = test::random_grid({32, 30}, {false, false}, 0.15, 61, CellKind::DirichletObstacle, 2);
  EmulatorParams p;
  p.model = ChannelModel::Mosfet;
  p.rtol = 1e-9;
  p.atol_volt = 1e-10;
  EmulatorParams pk = p;
  p.linear_solver = EmulatorParams::LinearSolver::Klu;
  pk.linear_solver = EmulatorParams::LinearSolver::Krylov;
  Emulator klu(g, p), kry(g, pk);
  ASSERT_STREQ(kry.linear_solver_name(), "krylov");
  const double rc = p.process.r_on_ohm * p.process.c_node_farad;
  double worst = 0.0;
  for (double t : {2 * rc, 20 * rc, 200 * rc, 1000 * rc}) {
    klu.advance_to(t);
    kry.advance_to(t);
    const std::vector<double> a = klu.voltages(), b = kry.voltages();
    for (Index c = 0; c < g.size(); ++c) worst = std::max(worst, std::fabs(a[uz(c)] - b[uz(c)]));
  }
  EXPECT_LE(worst, 1e-6);
}

// The MOSFET model's DC point at a low gate voltage (2um, V_gate 1.44 V: a channel
// whose lower terminal is above ~0.5 V is cut off, so half the signal range is cut off and the
// nodes near the ring are held by GMIN alone). Damped Newton used to stall there ("did not
// converge in 200 iterations"); the DC point must be a zero of the nodal currents and the state
// the transient (CVODE, an independent computation) reaches and keeps.
TEST(EmulatorMosfet, DcConvergesWithChannelsCutOffInsideTheSignalRange) {
  const Grid g = test::random_grid({24, 24}, {false, false}, 0.2, 3, CellKind::NeumannObstacle, 1);
  EmulatorParams p;
  p.model = ChannelModel::Mosfet;
  p.process.v_gate_volt = 1.44;
  p.rtol = 1e-9;
  p.atol_volt = 1e-12;
  validate(p);  // an accepted gate voltage (overdrive at V_high / 2)
  const Network net(g, p, channel_w_um(p.process, p.body_effect), p.process.v_gate_volt,
                    p.process.v_high_volt);
  const Index ns = net.states();
  const std::vector<double> zero(uz(ns), 0.0);
  std::vector<double> dc;
  ASSERT_NO_THROW(dc = dc_operating_point(net, zero));
  std::vector<double> i(uz(ns));
  net.currents(dc.data(), i.data());
  double imax = 0.0, vmax = 0.0;
  for (Index s = 0; s < ns; ++s) imax = std::max(imax, std::fabs(i[uz(s)])), vmax = std::max(vmax, dc[uz(s)]);
  EXPECT_LE(imax, 1e-17);  // amperes; one channel at V_high carries 1e-4 A
  EXPECT_LT(vmax, 0.6);    // the nodes stop where the channels from the ring cut off
  Emulator emu(g, p);
  const SettleResult r = emu.run_until_settled(1e-4, 1.0);
  EXPECT_TRUE(r.settled);
  emu.advance_to(1.0);  // 20 C / GMIN: also the nodes held by GMIN alone have settled
  const std::vector<double> v = emu.voltages();
  double worst = 0.0;
  for (Index s = 0; s < ns; ++s) worst = std::max(worst, std::fabs(v[uz(net.cell_of_state(s))] - dc[uz(s)]));
  EXPECT_LE(worst, 1e-6);
  std::printf("[ V_gate 1.44 V ] max node %.4f V, max |I(v_DC)| %.3g A, max |v(1 s) - v_DC| %.3g V\n", vmax,
              imax, worst);
}

// Settling of an empty N x N grid inside its ring from 0 V. With w = 1 - v / V_high the nodal
// equations are the 5-point heat equation with zero Dirichlet data; its modes are
// sin(pi k x / (N+1)) sin(pi l y / (N+1)) with rates 4 (sin^2(pi k / 2(N+1)) +
// sin^2(pi l / 2(N+1))) / RC, so tau_1 = RC / (8 sin^2(pi / 2(N+1))). The initial w = 1 projects
// on the slowest mode with a_11 = (2 / (N+1))^2 S^2, S = sum_x sin(pi x / (N+1)) =
// cot(pi / 2(N+1)); its maximum over nodes is a_11 m^2, m = max_x sin(pi x / (N+1)). Late in the
// transient max |v - v_DC| = V_high a_11 m^2 exp(-t / tau_1), so t_s = tau_1 ln(a_11 m^2 V_high / eps).
double theory_settling_s(int n, double rc_s, double v_high, double eps) {
  const double q = M_PI / (2.0 * (n + 1));
  const double tau1 = rc_s / (8.0 * std::sin(q) * std::sin(q));
  const double s = 1.0 / std::tan(q);
  const double a11 = std::pow(2.0 / (n + 1), 2) * s * s;
  double m = 0.0;
  for (int x = 1; x <= n; ++x) m = std::max(m, std::sin(M_PI * x / (n + 1)));
  return tau1 * std::log(a11 * m * m * v_high / eps);
}

TEST(EmulatorLinear, SettlingTimeMatchesSlowestModeTheory) {
  for (int n : {16, 33, 64, 128}) {
    const Grid g{GridShape({n, n})};
    EmulatorParams p = linear_ideal();
    Emulator emu(g, p);
    const double rc = p.process.r_on_ohm * p.process.c_node_farad;
    const double eps = 1e-3;
    const SettleResult r = emu.run_until_settled(eps, 1.0);
    ASSERT_TRUE(r.settled) << n;
    const double ts = theory_settling_s(n, rc, p.process.v_high_volt, eps);
    EXPECT_NEAR(r.settling_time_s / ts, 1.0, 0.02)
        << "N = " << n << ": " << r.settling_time_s << " s vs theory " << ts;
    std::printf("[ N = %d ] settling %.6g s, theory %.6g s, ratio %.5f (%s)\n", n, r.settling_time_s, ts,
                r.settling_time_s / ts, emu.linear_solver_name());
  }
}

TEST(EmulatorPassivity, DecaysMonotonicallyToZero) {
  for (ChannelModel model : {ChannelModel::Linear, ChannelModel::Mosfet}) {
    Grid g = test::random_grid({20, 17}, {false, false}, 0.15, 5, CellKind::NeumannObstacle, 0);
    EmulatorParams p;
    p.model = model;
    p.process.v_high_volt = 0.0;
    p.init_volt = 1.0;
    Emulator emu(g, p);
    std::vector<double> prev = emu.voltages();
    const double tau = 200 * p.process.r_on_ohm * p.process.c_node_farad;
    for (int k = 1; k <= 60; ++k) {
      emu.advance_to(tau * k / 10.0);
      const std::vector<double> v = emu.voltages();
      for (Index c = 0; c < g.size(); ++c) {
        if (g[c] == CellKind::NeumannObstacle) continue;  // isolated: keeps its charge
        ASSERT_LE(v[uz(c)], prev[uz(c)] + 10 * p.atol_volt)
            << to_string(model) << " cell " << c << " step " << k;
        ASSERT_GE(v[uz(c)], -10 * p.atol_volt);  // within the integration error
      }
      prev = v;
    }
    const SettleResult r = emu.run_until_settled(1e-3, 1.0);
    ASSERT_TRUE(r.settled);
    // Every node with a path to the ring (an unknown of the core's system) ends at 0 V; an
    // enclosed free region keeps its charge (no conducting path).
    const LaplaceSystem sys = assemble_laplace(g);
    const std::vector<double> v = emu.voltages();
    Index reached = 0;
    for (Index c = 0; c < g.size(); ++c) {
      if (sys.unknown_of_cell[uz(c)] >= 0) {
        EXPECT_LE(std::fabs(v[uz(c)]), 1e-3);
        ++reached;
      }
    }
    EXPECT_GT(reached, g.size() / 2);
  }
}

TEST(EmulatorReconfigure, PreservesVoltagesAndReachesNewSteadyState) {
  Grid a = test::random_grid({30, 24}, {false, false}, 0.15, 31, CellKind::DirichletObstacle, 1);
  EmulatorParams p = linear_ideal();
  p.rtol = 1e-9;
  p.atol_volt = 1e-11;
  Emulator emu(a, p);
  const SettleResult r0 = emu.run_until_settled(1e-3, 1.0);
  ASSERT_TRUE(r0.settled);
  emu.advance_to(0.3 * r0.settling_time_s + emu.time_s());
  // New network: obstacles become free, free cells become goals (the state set changes: new
  // pattern, KLU re-analysed).
  Grid b = a;
  b.set(Coord{3, 4}, CellKind::Goal);
  b.set(Coord{20, 10}, CellKind::Goal);
  for (Index c = 0; c < b.size(); c += 7)
    if (b[c] == CellKind::DirichletObstacle) b[c] = CellKind::Free;
  const std::vector<double> before = emu.voltages();
  emu.reconfigure(b);
  const std::vector<double> after = emu.voltages();
  for (Index c = 0; c < b.size(); ++c) {
    if (is_clamped(b[c])) {
      EXPECT_EQ(after[uz(c)], b[c] == CellKind::Goal ? 0.0 : p.process.v_high_volt);
    } else {
      EXPECT_EQ(after[uz(c)], before[uz(c)]) << c;  // an obstacle turned free starts at its old V_high
    }
  }
  ASSERT_TRUE(emu.run_until_settled(1e-9, 1.0).settled);
  const std::vector<double> v = emu.voltages(), phi = cholmod_phi(b);
  for (Index c = 0; c < b.size(); ++c) EXPECT_NEAR(v[uz(c)] / p.process.v_high_volt, phi[uz(c)], 1e-6) << c;
}

TEST(EmulatorReconfigure, FreeToNeumannWithSwitchesKeepsPattern) {
  // Finite clamps: every cell is a state node, so Free <-> Neumann changes keep the pattern
  // (CVodeReInit only). The new steady state is checked against the network's own physics:
  // a Neumann node is isolated, so it holds its voltage from the reconfiguration on.
  Grid a{GridShape({20, 16})};
  a.set(Coord{10, 8}, CellKind::Goal);
  EmulatorParams p;
  Emulator emu(a, p);
  emu.advance_to(2e-9);
  Grid b = a;
  for (Index x = 4; x < 16; ++x) b.set(Coord{x, 5}, CellKind::NeumannObstacle);
  const std::vector<double> before = emu.voltages();
  emu.reconfigure(b);
  EXPECT_EQ(emu.voltages(), before);
  ASSERT_TRUE(emu.run_until_settled(1e-6, 1.0).settled);
  const std::vector<double> v = emu.voltages();
  for (Index x = 4; x < 16; ++x) {
    const Index c = b.shape().index(Coord{x, 5});
    EXPECT_NEAR(v[uz(c)], before[uz(c)], 1e-9);
  }
  // Free cells: harmonic (the discrete mean-value property of the settled linear network with
  // equal conductances): each free node's voltage is the mean of its 4 neighbours' (ring V_high),
  // except next to a Neumann node or a clamp switch.
  for (Index y = 1; y + 1 < 16; ++y)
    for (Index x = 1; x + 1 < 20; ++x) {
      const Index c = b.shape().index(Coord{x, y});
      bool plain = b[c] == CellKind::Free;
      for (int ax = 0; ax < 2; ++ax)
        for (int d : {-1, 1}) plain = plain && b[b.shape().neighbor(c, ax, d)] == CellKind::Free;
      if (!plain) continue;
      double mean = 0.0;
      for (int ax = 0; ax < 2; ++ax)
        for (int d : {-1, 1}) mean += 0.25 * v[uz(b.shape().neighbor(c, ax, d))];
      EXPECT_NEAR(v[uz(c)], mean, 2e-6);
    }
}

TEST(EmulatorReconfigure, GateVoltageChangeScalesTheRate) {
  // Linear model: g = KP W/L (V_gate - V_high/2 - Vt); a new gate voltage scales every
  // conductance, so the slowest mode's rate scales by the overdrive ratio.
  const int n = 24;
  const Grid g{GridShape({n, n})};
  EmulatorParams p = linear_ideal();
  p.rtol = 1e-9;
  p.atol_volt = 1e-12;
  Emulator emu(g, p);
  const double rc = p.process.r_on_ohm * p.process.c_node_farad;
  const double q = M_PI / (2.0 * (n + 1)), tau1 = rc / (8.0 * std::sin(q) * std::sin(q));
  emu.advance_to(3 * tau1);
  const double v_gate2 = 3.0;
  const std::vector<double> before = emu.voltages();
  emu.set_gate_voltage(v_gate2);
  EXPECT_EQ(emu.voltages(), before);
  const double ratio =
      mid_overdrive_volt(p.process, true, v_gate2) / mid_overdrive_volt(p.process, true, 5.0);
  const double tau2 = tau1 / ratio;
  const double e1 = emu.max_error_to_dc();
  emu.advance_to(emu.time_s() + 2 * tau2);
  const double e2 = emu.max_error_to_dc();
  EXPECT_NEAR(std::log(e1 / e2), 2.0, 0.02);
}

TEST(EmulatorQuiescent, SettledArrayCostsNothing) {
  const Grid g = test::random_grid({16, 16}, {false, false}, 0.1, 3, CellKind::DirichletObstacle, 1);
  Emulator emu(g, linear_ideal());
  emu.advance_to(1e-5);  // thousands of time constants
  ASSERT_TRUE(emu.quiescent());
  const long steps = emu.stats().steps;
  for (int k = 1; k <= 1000; ++k) emu.advance_to(1e-5 + k * 1e-8);
  EXPECT_EQ(emu.stats().steps, steps);
  EXPECT_LE(emu.max_error_to_dc(), 1e-12);
}

TEST(EmulatorNoise, KtcNoiseHasTheRightSigma) {
  const Grid g{GridShape({100, 100})};
  EmulatorParams p = linear_ideal();
  Emulator emu(g, p);
  const std::vector<double> v = emu.voltages();
  const std::vector<double> s1 = emu.sample(7), s2 = emu.sample(7);
  double sum2 = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) sum2 += (s1[i] - v[i]) * (s1[i] - v[i]);
  const double sigma = std::sqrt(sum2 / static_cast<double>(v.size()));
  const double expect = std::sqrt(1.380649e-23 * 300.0 / 50e-15);  // sqrt(kT/C) = 0.288 mV
  EXPECT_NEAR(sigma / expect, 1.0, 0.03);
  EXPECT_NE(s1, s2);  // a fresh draw at every sample instant
}

TEST(EmulatorMismatch, PelgromSigmaAndReproducible) {
  const Grid g{GridShape({60, 60})};
  EmulatorParams p;
  p.model = ChannelModel::Mosfet;
  p.mismatch_seed = 42;
  const Network a(g, p, channel_w_um(p.process, true), p.process.v_gate_volt, p.process.v_high_volt);
  double s2 = 0.0, s1 = 0.0;
  for (const auto& ch : a.channels()) s1 += ch.dvt_volt, s2 += ch.dvt_volt * ch.dvt_volt;
  const double n = static_cast<double>(a.channels().size());
  const double sigma = std::sqrt(s2 / n - (s1 / n) * (s1 / n));
  const double expect = p.process.a_vt_volt_um / std::sqrt(a.w_um() * p.process.l_um);
  EXPECT_NEAR(sigma / expect, 1.0, 0.03);
  EXPECT_NEAR(s1 / n, 0.0, 4 * expect / std::sqrt(n));
  // Same seed, same transistors, even after cells change kind.
  Grid g2 = g;
  g2.set(Coord{5, 5}, CellKind::NeumannObstacle);
  const Network b(g2, p, a.w_um(), p.process.v_gate_volt, p.process.v_high_volt);
  ASSERT_EQ(a.channels().size(), b.channels().size());
  for (std::size_t k = 0; k < a.channels().size(); ++k)
    EXPECT_EQ(a.channels()[k].dvt_volt, b.channels()[k].dvt_volt);
}

TEST(EmulatorParamsTest, PresetsAndTheirLinearisation) {
  for (const auto& name : process_preset_names()) {
    EmulatorParams p;
    p.process = process_preset(name);
    EXPECT_NO_THROW(validate(p)) << name;
    // W is sized so the level-1 conductance at Vds -> 0, V_s = V_high / 2 is 1 / R_on.
    const double w = channel_w_um(p.process, true);
    const double vs = 0.5 * p.process.v_high_volt;
    const double vt = p.process.vt0_volt + p.process.gamma_sqrt_volt * (std::sqrt(p.process.phi_volt + vs) -
                                                                        std::sqrt(p.process.phi_volt));
    const double g = p.process.kp_amp_per_volt2 * w / p.process.l_um * (p.process.v_gate_volt - vs - vt);
    EXPECT_NEAR(g * p.process.r_on_ohm, 1.0, 1e-12) << name;
  }
  EXPECT_THROW(process_preset("1um"), InputError);
}

TEST(EmulatorParamsTest, BadParametersAreInputErrors) {
  const Grid g{GridShape({4, 4})};
  auto expect_bad = [&](auto mutate, const char* field) {
    EmulatorParams p;
    mutate(p);
    test::expect_input_error([&] { Emulator emu(g, p); }, {field});
  };
  expect_bad([](EmulatorParams& p) { p.process.c_node_farad = -1e-15; }, "c_node_farad");
  expect_bad([](EmulatorParams& p) { p.process.c_node_farad = 0.0; }, "c_node_farad");
  expect_bad([](EmulatorParams& p) { p.process.r_on_ohm = 0.0; }, "r_on_ohm");
  expect_bad([](EmulatorParams& p) { p.process.r_on_ohm = -5.0; }, "r_on_ohm");
  expect_bad([](EmulatorParams& p) { p.process.r_on_ohm = std::nan(""); }, "r_on_ohm");
  expect_bad([](EmulatorParams& p) { p.process.v_high_volt = std::nan(""); }, "v_high_volt");
  expect_bad([](EmulatorParams& p) { p.init_volt = INFINITY; }, "init_volt");
  expect_bad([](EmulatorParams& p) { p.process.v_gate_volt = 0.5; }, "v_gate_volt");  // below VTO = 0.8 V
  expect_bad([](EmulatorParams& p) { p.process.r_switch_ohm = 0.0; }, "r_switch_ohm");
  Emulator emu(g, EmulatorParams{});
  EXPECT_THROW(emu.set_gate_voltage(0.1), InputError);
  EXPECT_THROW(emu.advance_to(-1.0), InputError);
  EXPECT_THROW(emu.reconfigure(Grid{GridShape({5, 4})}), InputError);
  EXPECT_THROW(emu.run_until_settled(-1e-3, 1.0), InputError);
}

// ---- the CLI ----

int run_cli(const std::string& args, std::string* out = nullptr) {
  const std::string dir = test::process_temp_dir().string();
  const std::string o = dir + "/hfgrid_emulate_stdout.txt";
  const int rc = std::system(
      (std::string(HFGRID_CLI) + " " + args + " > " + o + " 2> " + dir + "/hfgrid_emulate_stderr.txt")
          .c_str());
  if (out) {
    std::ifstream f(o);
    out->assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  }
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string write_map(const std::string& name) {
  const std::string path = test::process_temp_dir().string() + "/" + name;
  std::ofstream f(path);
  f << "type octile\nheight 12\nwidth 14\nmap\n";
  for (int y = 0; y < 12; ++y) f << (y == 6 ? "....@@@@......\n" : "..............\n");
  return path;
}

TEST(EmulateCli, JsonAndExitCodes) {
  const std::string map = write_map("emu_cli.map");
  const std::string npy = test::process_temp_dir().string() + "/emu_cli_v.npy";
  std::string out;
  ASSERT_EQ(run_cli("emulate --map " + map + " --goal 2,2 --ideal-clamps --until-settled --json --out " + npy,
                    &out),
            0)
      << out;
  for (const char* key :
       {"\"settled\":true", "\"settling_time_s\"", "\"t_end_s\"", "\"steps\"", "\"wall_s\"", "\"nodes\":168"})
    EXPECT_NE(out.find(key), std::string::npos) << key << " in " << out;
  std::vector<Index> ext;
  const std::vector<double> v = read_npy_field(npy, &ext);
  EXPECT_EQ(ext, (std::vector<Index>{14, 12}));
  EXPECT_EQ(v[2 + 14 * 2], 0.0);  // the goal, ideally clamped
  EXPECT_EQ(v[5 + 14 * 6], 1.0);  // an obstacle at V_high
  // The cap hit: settled false, exit 1.
  ASSERT_EQ(run_cli("emulate --map " + map + " --until-settled --t-max 1e-10 --json", &out), 1);
  EXPECT_NE(out.find("\"settled\":false"), std::string::npos) << out;
  // Bad parameters: exit 2.
  EXPECT_EQ(run_cli("emulate --map " + map + " --t-end 1e-8 --c-node -1e-15"), 2);
  EXPECT_EQ(run_cli("emulate --map " + map + " --t-end 1e-8 --r-on 0"), 2);
  EXPECT_EQ(run_cli("emulate --map " + map + " --t-end 1e-8 --r-on nan"), 2);
  EXPECT_EQ(run_cli("emulate --map " + map + " --t-end 1e-8 --v-gate 0.3"), 2);
  EXPECT_EQ(run_cli("emulate --map " + map + " --t-end 1e-8 --model bjt"), 2);
  EXPECT_EQ(run_cli("emulate --map " + map), 2);  // neither --t-end nor --until-settled
  EXPECT_EQ(run_cli("emulate --map " + map + " --t-end 1e-8 --until-settled"), 2);  // both
  EXPECT_EQ(run_cli("emulate --map " + map + " --t-end 1e-8 --goal 99,1"), 2);
  EXPECT_EQ(run_cli("emulate --map /nonexistent.map --t-end 1e-8"), 2);
}

// On a terminal, --until-settled draws its progress (the error's decay towards the tolerance) on
// one line that ends "settled".
TEST(EmulateCli, UntilSettledShowsProgressOnATerminal) {
  const std::string map = write_map("emu_tty.map");
  const auto r =
      test::run_with_tty_stderr({HFGRID_CLI, "emulate", "--map", map, "--goal", "2,2", "--until-settled"});
  ASSERT_EQ(r.code, 0) << r.tty;
  EXPECT_NE(r.tty.find("\remulate ["), std::string::npos) << r.tty;
  EXPECT_NE(r.tty.find("100% elapsed"), std::string::npos) << r.tty;
  EXPECT_NE(r.tty.find("max |v - v_DC| = "), std::string::npos) << r.tty;
  // the line ends (a terminal shows "\n" as "\r\n": termios ONLCR)
  EXPECT_TRUE(r.tty.find(", settled   \n") != std::string::npos ||
              r.tty.find(", settled   \r\n") != std::string::npos)
      << r.tty;
}

// ---- The design rule (docs/analog-model.md, "Clamp topology") ----

/// For each reachable free cell (4-connected to a goal through free cells) that is not a goal:
/// the smallest rise from it to a free or goal neighbour, volts (positive: a strict local
/// minimum of the settled array). Other cells, and cells without such neighbours: NaN.
std::vector<double> smallest_rise(const Grid& g, const std::vector<double>& v) {
  const std::vector<char> reach = reachable_from(g, cells_of_kind(g, CellKind::Goal));
  std::vector<double> rise(uz(g.size()), std::numeric_limits<double>::quiet_NaN());
  for (Index c = 0; c < g.size(); ++c) {
    if (g[c] != CellKind::Free || !reach[uz(c)]) continue;
    double r = std::numeric_limits<double>::infinity();
    for (int a = 0; a < g.dims(); ++a)
      for (int d : {-1, +1}) {
        const Index nb = g.shape().neighbor(c, a, d);
        if (nb < 0 || nb == c || (g[nb] != CellKind::Free && g[nb] != CellKind::Goal)) continue;
        r = std::min(r, v[uz(nb)] - v[uz(c)]);
      }
    if (std::isfinite(r)) rise[uz(c)] = r;
  }
  return rise;
}

/// Strict local minima other than goals: cells whose every free or goal neighbour is higher by
/// more than `eps_volt`.
Index spurious_minima(const Grid& g, const std::vector<double>& v, double eps_volt) {
  Index count = 0;
  for (double r : smallest_rise(g, v)) count += r > eps_volt ? 1 : 0;  // NaN compares false
  return count;
}

/// The depth of the deepest such minimum (volts; 0 when there is none).
double deepest_spurious_minimum(const Grid& g, const std::vector<double>& v) {
  double deepest = 0.0;
  for (double r : smallest_rise(g, v))
    if (r > deepest) deepest = r;
  return deepest;
}

Grid street_map(const std::string& name, Index scale) {
  Grid g = read_movingai_map(std::string(HFGRID_MOVINGAI_DIR) + "/" + name);
  if (scale > 1) g = downscale_any_blocked(g, scale);
  g.set_obstacle_kind(CellKind::DirichletObstacle);
  return g;
}

/// A goal at the free cell nearest the centre.
void place_central_goal(Grid& g) {
  const Index w = g.shape().extent(0), h = g.shape().extent(1);
  Index best = -1, best_d = 0;
  for (Index c = 0; c < g.size(); ++c) {
    if (g[c] != CellKind::Free) continue;
    const Index d = std::abs(c % w - w / 2) + std::abs(c / w - h / 2);
    if (best < 0 || d < best_d) best = c, best_d = d;
  }
  ASSERT_GE(best, 0);
  g[best] = CellKind::Goal;
}

/// How deep the MOSFET model's junction leakage can make a dip (volts): GMIN from each of a node's
/// at most 2n channel terminals to the bulk (0 V) draws at most 2n GMIN V_high, which the node's
/// channels must bring in; one channel of conductance g_min carries it with a drop of
/// 2n GMIN V_high / g_min, the deepest a strict minimum can be (KCL at the node). g_min: the level-1
/// conductance at Vds = 0 at the top of the range (V_s = V_high) with a 4-sigma threshold.
double leakage_dip_bound_volt(const EmulatorParams& p, int dims) {
  if (p.model != ChannelModel::Mosfet || p.process.gmin_siemens <= 0.0) return 0.0;
  const ProcessParams& pp = p.process;
  const double w_um = channel_w_um(pp, p.body_effect);
  double vov = pp.v_gate_volt - pp.v_high_volt - threshold_volt(pp, p.body_effect, pp.v_high_volt);
  if (p.mismatch_seed) vov -= 4.0 * pp.a_vt_volt_um / std::sqrt(w_um * pp.l_um);
  const double g_min = pp.kp_amp_per_volt2 * w_um / pp.l_um * vov;
  return 2.0 * dims * pp.gmin_siemens * pp.v_high_volt / g_min;
}

// With the rail topology and finite clamp switches, no reachable free cell but a
// goal is a strict local minimum of the exact DC solution (by more than its error, 1e-9 V, and,
// for the MOSFET model, the dip its junction leakage to the bulk can make: below 1e-7 V here,
// 1/2000 of an LSB at 12 bits): on the four street maps at their own
// size (256) and scaled to 128 and 64, and random maps at N = 16..256; both presets, linear and
// MOSFET models, with and without Pelgrom mismatch (the MOSFET model on a subset: its Newton DC
// point costs seconds at 256^2).
TEST(EmulatorDesignRule, RailTopologyHasNoSpuriousMinima) {
  std::vector<std::pair<std::string, Grid>> maps;
  for (const char* m : {"Berlin_1_256.map", "Boston_2_256.map", "Denver_2_256.map", "Milan_2_256.map"})
    for (Index scale : {1, 2, 4})
      maps.emplace_back(std::string(m) + "/" + std::to_string(scale), street_map(m, scale));
  for (Index n : {16, 64, 128, 256}) {
    Grid g = generate_random({n, n}, 0.25, static_cast<std::uint64_t>(n));
    g.set_obstacle_kind(CellKind::DirichletObstacle);
    maps.emplace_back("random " + std::to_string(n), g);
  }
  for (auto& [what, g] : maps) {
    if (g.count(CellKind::Goal) == 0) place_central_goal(g);
    const Index n = g.shape().extent(0);
    for (const std::string preset : {"2um", "65nm"})
      for (ChannelModel model : {ChannelModel::Linear, ChannelModel::Mosfet})
        for (bool mismatch : {false, true}) {
          if (model == ChannelModel::Mosfet && n > 64 && !(mismatch && preset == "2um" && what[0] == 'B'))
            continue;
          EmulatorParams p;
          p.clamp_topology = ClampTopology::Rail;
          p.process = process_preset(preset);
          p.model = model;
          if (mismatch) p.mismatch_seed = 3;
          ASSERT_TRUE(design_rule_ok(p));
          const std::vector<double> v = test::exact_dc_per_cell(g, p);
          const double eps = 1e-9 + leakage_dip_bound_volt(p, 2);
          ASSERT_LT(eps, 1e-7);
          EXPECT_EQ(spurious_minima(g, v, eps), 0)
              << what << ", " << preset << ", " << to_string(model) << (mismatch ? ", mismatch" : "");
        }
  }
}

// The node topology with the same finite switches has such minima (the check can fail): behind
// the thin walls of a maze an obstacle node, pulled down by the free cells on one side, pulls
// the cells on the other side below their neighbours.
TEST(EmulatorDesignRule, NodeTopologyHasSpuriousMinimaBehindThinWalls) {
  Grid g = generate_maze({64, 64}, 2, 5);
  g.set_obstacle_kind(CellKind::DirichletObstacle);
  place_central_goal(g);
  EmulatorParams p;
  p.clamp_topology = ClampTopology::Node;
  ASSERT_FALSE(design_rule_ok(p));
  const std::vector<double> vn = test::exact_dc_per_cell(g, p);
  const Index node = spurious_minima(g, vn, 1e-9);
  EXPECT_GT(node, 0);
  // real minima, not rounding: deeper than a 12-bit LSB (0.24 mV at V_high = 1 V)
  const double depth = deepest_spurious_minimum(g, vn);
  EXPECT_GT(depth, 0.25e-3);
  std::printf("node topology, 64x64 maze, 2um: %ld spurious minima, the deepest %.2f mV\n",
              static_cast<long>(node), depth * 1e3);
  p.clamp_topology = ClampTopology::Rail;
  EXPECT_EQ(spurious_minima(g, test::exact_dc_per_cell(g, p), 1e-9), 0);
  // Ideal clamps: the two topologies are one network.
  p.ideal_clamps = true;
  EXPECT_TRUE(design_rule_ok(p));
  EXPECT_EQ(spurious_minima(g, test::exact_dc_per_cell(g, p), 1e-9), 0);
}

// The rail topology's free cells see the ideal-clamp network: the exact DC solutions agree to
// round-off, and a goal cell reads 0 V (its node is held by its switch alone).
TEST(EmulatorDesignRule, RailTopologyEqualsIdealClampsOnFreeCells) {
  Grid g = street_map("Boston_2_256.map", 4);
  place_central_goal(g);
  EmulatorParams rail, ideal;
  rail.clamp_topology = ClampTopology::Rail;
  ideal.ideal_clamps = true;
  const std::vector<double> vr = test::exact_dc_per_cell(g, rail), vi = test::exact_dc_per_cell(g, ideal);
  double worst = 0.0;
  for (Index c = 0; c < g.size(); ++c) worst = std::max(worst, std::fabs(vr[uz(c)] - vi[uz(c)]));
  EXPECT_LE(worst, 1e-12);
  for (Index c : cells_of_kind(g, CellKind::Goal)) EXPECT_NEAR(vr[uz(c)], 0.0, 1e-12);
}

}  // namespace
}  // namespace hfgrid::emulator
