// Sweep measurements against independent references: the settling time of an empty grid against
// the analytic slowest mode, validity and the smallest drop against brute force (on CHOLMOD
// fields, random codes and the emulator's own read-out).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hfgrid/core/field.h"
#include "hfgrid/core/map_generator.h"
#include "hfgrid/emulator/emulator.h"
#include "hfgrid/sweep/sweep_run.h"

namespace hfgrid::sweep {
namespace {

RunSpec base_run(Index n) {
  RunSpec r;
  r.n = n;
  r.process = "2um";
  r.v_gate_volt = 5.0;
  r.c_node_farad = 50e-15;
  r.adc_bits = 10;
  return r;
}

/// The settling time of the empty n x n grid inside its ring from 0 V to eps (the derivation of
/// docs/sweeps.md): modes sin(pi k x/(N+1)) sin(pi l y/(N+1)), slowest rate 8 sin^2(pi/2(N+1)) / RC;
/// the uniform start projects with a11 = (2/(N+1))^2 cot^2(pi/2(N+1)) and peaks at m^2.
double analytic_settle_s(Index n, double rc_s, double v_high, double eps) {
  const double q = M_PI / (2.0 * static_cast<double>(n + 1));
  const double tau1 = rc_s / (8.0 * std::sin(q) * std::sin(q));
  const double cot = std::cos(q) / std::sin(q);
  const double a11 = std::pow(2.0 / static_cast<double>(n + 1), 2) * cot * cot;
  const double m =
      (n % 2 == 1) ? 1.0 : std::cos(q);  // max_x sin(pi x / (N+1)): 1 at the middle, or beside it
  return tau1 * std::log(a11 * m * m * v_high / eps);
}

TEST(SweepSettling, EmptyGridMatchesTheSlowestModeTheory) {
  for (Index n : {16, 33, 64}) {
    RunSpec r = base_run(n);
    r.goal = GoalPlacement::None;
    const RunResult res = execute_run(r, SweepSettings{});
    ASSERT_EQ(res.status, "ok") << n;
    const double eps = 1.0 / 2048.0;  // half an LSB of 10 bits at V_high = 1 V
    EXPECT_DOUBLE_EQ(res.settle_tol_volt, eps);
    const double expect = analytic_settle_s(n, 10e3 * 50e-15, 1.0, eps);
    EXPECT_NEAR(res.settling_time_s / expect, 1.0, 0.02) << "n=" << n << " measured " << res.settling_time_s;
    EXPECT_NEAR(res.settle_theory_s / expect, 1.0, 1e-9);
  }
}

TEST(SweepSettling, GateVoltageScalesRonByTheOverdrive) {
  RunSpec r = base_run(24);
  r.goal = GoalPlacement::None;
  r.v_gate_volt = 3.0;
  const RunResult res = execute_run(r, SweepSettings{});
  ASSERT_EQ(res.status, "ok");
  // Level-1 small-signal conductance KP W/L (Vg - Vs - Vt(Vs)) at Vs = V_high/2 = 0.5 V, with
  // Vt(Vs) = VTO + GAMMA (sqrt(PHI + Vs) - sqrt(PHI)) (2um preset: 0.8 V, 0.5 sqrt(V), 0.6 V):
  // R_on scales by the overdrive ratio from the preset's 5 V gate.
  const double vt = 0.8 + 0.5 * (std::sqrt(0.6 + 0.5) - std::sqrt(0.6));
  const double r_on = 10e3 * (5.0 - 0.5 - vt) / (3.0 - 0.5 - vt);
  EXPECT_NEAR(res.r_on_ohm / r_on, 1.0, 1e-9);
  const double expect = analytic_settle_s(24, r_on * 50e-15, 1.0, 1.0 / 2048.0);
  EXPECT_NEAR(res.settling_time_s / expect, 1.0, 0.02);
}

// ---- brute-force references ----

bool enterable(CellKind k) { return k == CellKind::Free || k == CellKind::Goal; }

/// Reachability by repeated sweeps until nothing changes (no queue, no labels).
std::vector<char> brute_reachable(const Grid& g) {
  const Index w = g.shape().extent(0), h = g.shape().extent(1);
  std::vector<char> r(static_cast<std::size_t>(g.size()), 0);
  for (bool changed = true; changed;) {
    changed = false;
    for (Index y = 0; y < h; ++y)
      for (Index x = 0; x < w; ++x) {
        const Index c = x + w * y;
        if (g[c] != CellKind::Free || r[static_cast<std::size_t>(c)]) continue;
        const Index nx[4] = {x, x - 1, x + 1, x}, ny[4] = {y - 1, y, y, y + 1};
        for (int d = 0; d < 4; ++d) {
          if (nx[d] < 0 || ny[d] < 0 || nx[d] >= w || ny[d] >= h) continue;
          const Index nb = nx[d] + w * ny[d];
          if (g[nb] == CellKind::Goal || r[static_cast<std::size_t>(nb)])
            r[static_cast<std::size_t>(c)] = 1, changed = true;
        }
      }
  }
  return r;
}

/// The descent unit's walk from every reachable cell, step by step (docs/chip.md: lowest code
/// among enterable neighbours in DIR order, strictly lower replaces); percent reaching a goal.
double brute_validity(const Grid& g, const std::vector<double>& code) {
  const Index w = g.shape().extent(0), h = g.shape().extent(1);
  const auto reach = brute_reachable(g);
  Index total = 0, ok = 0;
  for (Index s = 0; s < g.size(); ++s) {
    if (!reach[static_cast<std::size_t>(s)]) continue;
    ++total;
    Index c = s;
    for (Index step = 0; step <= g.size(); ++step) {
      if (g[c] == CellKind::Goal) {
        ++ok;
        break;
      }
      const Index x = c % w, y = c / w;
      const Index nx[4] = {x, x - 1, x + 1, x}, ny[4] = {y - 1, y, y, y + 1};
      Index best = -1;
      double bc = code[static_cast<std::size_t>(c)];
      for (int d = 0; d < 4; ++d) {
        if (nx[d] < 0 || ny[d] < 0 || nx[d] >= w || ny[d] >= h) continue;
        const Index nb = nx[d] + w * ny[d];
        if (enterable(g[nb]) && code[static_cast<std::size_t>(nb)] < bc)
          best = nb, bc = code[static_cast<std::size_t>(nb)];
      }
      if (best < 0) break;
      c = best;
    }
  }
  return total ? 100.0 * static_cast<double>(ok) / static_cast<double>(total) : -1.0;
}

double brute_min_drop(const Grid& g, const std::vector<double>& v) {
  const Index w = g.shape().extent(0), h = g.shape().extent(1);
  const auto reach = brute_reachable(g);
  double best = INFINITY;
  for (Index c = 0; c < g.size(); ++c) {
    if (!reach[static_cast<std::size_t>(c)]) continue;
    const Index x = c % w, y = c / w;
    double drop = -INFINITY;
    const Index nx[4] = {x, x - 1, x + 1, x}, ny[4] = {y - 1, y, y, y + 1};
    for (int d = 0; d < 4; ++d)
      if (nx[d] >= 0 && ny[d] >= 0 && nx[d] < w && ny[d] < h && enterable(g[nx[d] + w * ny[d]]))
        drop =
            std::max(drop, v[static_cast<std::size_t>(c)] - v[static_cast<std::size_t>(nx[d] + w * ny[d])]);
    best = std::min(best, drop);
  }
  return best;
}

std::vector<double> brute_codes(const std::vector<double>& v, double v_high, int bits) {
  std::vector<double> c;
  const double levels = std::pow(2.0, bits);
  for (double x : v) c.push_back(std::min(levels - 1, std::max(0.0, std::floor(x / v_high * levels))));
  return c;
}

TEST(SweepValidity, RandomCodesAgainstBruteForce) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    Grid g = generate_random({7, 6}, 0.25, 100 + static_cast<std::uint64_t>(trial));
    g[static_cast<Index>(rng() % 42)] = CellKind::Goal;
    std::vector<double> codes(42);
    for (double& c : codes) c = static_cast<double>(rng() % 6);  // few levels: many ties and plateaus
    const DescentValidity dv = descent_validity(g, codes);
    EXPECT_DOUBLE_EQ(dv.percent, brute_validity(g, codes)) << "trial " << trial;
    Index reach = 0;
    for (char r : brute_reachable(g)) reach += r;
    EXPECT_EQ(dv.reachable, reach);
  }
}

TEST(SweepValidity, QuantisedCholmodFieldAgainstBruteForce) {
  Grid g = generate_random({24, 24}, 0.2, 3);
  g[12 + 24 * 12] = CellKind::Goal;
  const FieldResult f = compute_field(g, BoundaryMix::Dirichlet, 1.0, Method::Cholmod);
  const std::vector<double> v = f.field.phi_values();  // volts at V_high = 1
  double last = -1;
  for (int bits : {6, 8, 10, 14}) {
    const auto codes = quantise(v, 1.0, bits);
    EXPECT_EQ(codes, brute_codes(v, 1.0, bits));
    const double p = descent_validity(g, codes).percent;
    EXPECT_DOUBLE_EQ(p, brute_validity(g, codes)) << bits;
    EXPECT_GE(p, last);  // more bits never hurt on this field
    last = p;
  }
  EXPECT_LT(descent_validity(g, quantise(v, 1.0, 6)).percent, 100.0);  // the test can fail
  EXPECT_DOUBLE_EQ(min_descent_drop(g, v, reachable_from_goals(g)), brute_min_drop(g, v));
  EXPECT_GT(brute_min_drop(g, v), 0.0);  // a harmonic function has no interior minimum
}

TEST(SweepValidity, EmulatorReadoutAgainstBruteForce) {
  // A Dirichlet serpentine maze at 7 bits, without kT/C noise: the descent on the emulator's
  // read-out, redone here from the emulator alone.
  RunSpec r = base_run(15);
  r.map.family = MapFamily::Maze;
  r.map.corridor_width = 1;
  r.goal = GoalPlacement::Corner;
  r.adc_bits = 7;
  SweepSettings s;
  s.kt_c_noise = false;
  const RunResult res = execute_run(r, s);
  ASSERT_EQ(res.status, "ok");
  const Grid g = run_grid(r, CellKind::DirichletObstacle);
  emulator::Emulator emu(g, emulator_params(r, s));
  const auto st = emu.run_until_settled(1.0 / 256.0, s.t_max_s);
  ASSERT_TRUE(st.settled);
  EXPECT_NEAR(st.settling_time_s, res.settling_time_s, 1e-15);
  const double expect = brute_validity(g, brute_codes(emu.voltages(), 1.0, 7));
  EXPECT_DOUBLE_EQ(res.validity_percent, expect);
  EXPECT_LT(expect, 100.0);  // Dirichlet corridors: the field underflows 7 bits far from the goal
  EXPECT_NEAR(res.min_drop_volt, brute_min_drop(g, emu.dc_voltages()), 1e-15);
}

TEST(SweepSettling, BitsOnOneArrayEqualSeparateRuns) {
  // execute_runs settles one array through 8, 10, 12 bits in turn; each result must be that of
  // a separate run (a separate emulator), settling time and steps alike.
  std::vector<RunSpec> runs;
  for (int b : {12, 8, 10}) {
    RunSpec r = base_run(20);
    r.boundary = BoundaryMix::Mixed;
    r.k = 0.5;
    r.map.family = MapFamily::Random;
    r.map.density = 0.2;
    r.map.seed = 9;
    r.adc_bits = b;
    runs.push_back(r);
  }
  SweepSettings s;
  s.kt_c_noise = false;
  const auto grouped = execute_runs(runs, s);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RunResult one = execute_run(runs[i], s);
    ASSERT_EQ(one.status, "ok");
    EXPECT_NEAR(grouped[i].settling_time_s / one.settling_time_s, 1.0, 1e-9) << runs[i].adc_bits;
    EXPECT_EQ(grouped[i].steps, one.steps) << runs[i].adc_bits;
    EXPECT_EQ(grouped[i].validity_percent, one.validity_percent) << runs[i].adc_bits;
  }
  EXPECT_LT(grouped[1].settling_time_s, grouped[2].settling_time_s);
  EXPECT_LT(grouped[2].settling_time_s, grouped[0].settling_time_s);
}

TEST(SweepValidity, EmptyGridFullyValidAtTwelveBits) {
  RunSpec r = base_run(16);
  r.adc_bits = 12;
  const RunResult res = execute_run(r, SweepSettings{});
  ASSERT_EQ(res.status, "ok");
  EXPECT_EQ(res.reachable_cells, 16 * 16 - 1);
  EXPECT_DOUBLE_EQ(res.validity_percent, 100.0);
  EXPECT_GT(res.min_drop_lsb, 1.0);
}

TEST(SweepValidity, GuaranteedValidityOfAHandComputedCorridor) {
  // A 3 x 1 corridor: goal, then two free cells at 0.1 and 0.2 V; LSB 10 mV.
  Grid g(GridShape({3, 1}));
  g[0] = CellKind::Goal;
  // delta 10 mV: both drops (100 mV) exceed LSB + 2 delta = 30 mV, both cells above LSB + delta.
  EXPECT_DOUBLE_EQ(guaranteed_validity_percent(g, {0.0, 0.1, 0.2}, 0.01, 0.01), 100.0);
  // delta 50 mV: the margin is 110 mV > 100 mV: neither cell is safe.
  EXPECT_DOUBLE_EQ(guaranteed_validity_percent(g, {0.0, 0.1, 0.2}, 0.01, 0.05), 0.0);
  // The far cell only 20 mV above its neighbour (< 30 mV): it alone is unsafe.
  EXPECT_DOUBLE_EQ(guaranteed_validity_percent(g, {0.0, 0.1, 0.12}, 0.01, 0.01), 50.0);
  // A branch: a 2 x 2 array, goal at (0, 0), A = (1, 0) and B = (0, 1) beside it, C = (1, 1)
  // beside both. LSB 10 mV, delta 10 mV: margin 30 mV. B at 25 mV drops less than that: unsafe;
  // A at 40 mV is safe; C at 200 mV may go to B (within 30 mV of its best, B itself): unsafe.
  Grid sq(GridShape({2, 2}));
  sq[0] = CellKind::Goal;
  EXPECT_NEAR(guaranteed_validity_percent(sq, {0.0, 0.04, 0.025, 0.2}, 0.01, 0.01), 100.0 / 3.0, 1e-12);
  // B at 45 mV is safe, and so is C (its candidates A and B both are).
  EXPECT_DOUBLE_EQ(guaranteed_validity_percent(sq, {0.0, 0.04, 0.045, 0.2}, 0.01, 0.01), 100.0);
  // C at 60 mV: its drop to A (20 mV) is below the margin.
  EXPECT_NEAR(guaranteed_validity_percent(sq, {0.0, 0.04, 0.045, 0.06}, 0.01, 0.01), 200.0 / 3.0, 1e-12);
}

TEST(SweepValidity, GuaranteedValidityHoldsForEveryReadoutWithinDelta) {
  // A CHOLMOD field on a random map; 300 read-outs with per-cell errors in [-delta, delta]
  // (uniform, and at the extremes +-delta) quantised at 8 bits: none is below the guarantee,
  // and two of them never differ by more than 100 - G.
  Grid g = generate_random({20, 20}, 0.15, 7);
  g[10 + 20 * 10] = CellKind::Goal;
  const std::vector<double> v =
      compute_field(g, BoundaryMix::Dirichlet, 1.0, Method::Cholmod).field.phi_values();
  const double lsb = 1.0 / 256.0, delta = 0.6 * lsb;
  const double guaranteed = guaranteed_validity_percent(g, v, lsb, delta);
  EXPECT_GT(guaranteed, 20.0);  // the test means something
  EXPECT_LT(guaranteed, 100.0);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-delta, delta);
  double lo = 100.0, hi = 0.0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<double> read = v;
    for (double& x : read) x += trial % 2 == 0 ? u(rng) : (rng() % 2 ? delta : -delta);
    const double p = descent_validity(g, quantise(read, 1.0, 8)).percent;
    EXPECT_GE(p, guaranteed) << "trial " << trial;
    lo = std::min(lo, p), hi = std::max(hi, p);
  }
  EXPECT_LE(hi - lo, 100.0 - guaranteed);
  EXPECT_GT(hi - lo, 0.0);  // the read-outs do differ
}

}  // namespace
}  // namespace hfgrid::sweep
