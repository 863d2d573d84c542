// Unit tests of the analog core's engine (no SystemC): the port decode against an independent
// statement of docs/chip.md's channel rule, the DAC mappings, the SAR search against floor(), and
// the equilibrium shortcut against an emulator that integrates every interval.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hfgrid/core/error.h"
#include "hfgrid/core/map_generator.h"
#include "hfgrid/cosim/analog_engine.h"
#include "hfgrid/cosim/dac_mapping.h"

namespace hfgrid::cosim {
namespace {

struct Ports {
  std::vector<std::uint8_t> hi, lo, h, v;
};

// The array-control decode of docs/chip.md, written out: clamp_hi for Dirichlet obstacles and
// sources, clamp_lo for goals, a channel on unless an end is Neumann (the ring is never Neumann).
Ports ports_of(const Grid& g) {
  const Index w = g.shape().extent(0), h = g.shape().extent(1);
  Ports p;
  p.hi.assign(static_cast<std::size_t>(w * h), 0), p.lo = p.hi;
  auto neu = [&](Index x, Index y) {
    return x >= 0 && y >= 0 && x < w && y < h && g[x + w * y] == CellKind::NeumannObstacle;
  };
  for (Index c = 0; c < w * h; ++c) {
    p.hi[static_cast<std::size_t>(c)] = g[c] == CellKind::DirichletObstacle || g[c] == CellKind::Source;
    p.lo[static_cast<std::size_t>(c)] = g[c] == CellKind::Goal;
  }
  for (Index y = 0; y < h; ++y)
    for (Index x = 0; x <= w; ++x) p.h.push_back(!(neu(x - 1, y) || neu(x, y)));
  for (Index y = 0; y <= h; ++y)
    for (Index x = 0; x < w; ++x) p.v.push_back(!(neu(x, y - 1) || neu(x, y)));
  return p;
}

TEST(CosimDecode, RoundTripsEveryKind) {
  Grid g = generate_random({16, 16}, 0.3, 5);
  std::mt19937 rng(3);
  for (Index c = 0; c < g.size(); ++c)
    if (g[c] == CellKind::DirichletObstacle && rng() % 2) g[c] = CellKind::NeumannObstacle;
  g[17] = CellKind::Goal, g[40] = CellKind::Goal, g[255] = CellKind::NeumannObstacle;
  const Ports p = ports_of(g);
  const Grid d = AnalogEngine::decode(16, 16, p.hi, p.lo, p.h, p.v);
  for (Index c = 0; c < g.size(); ++c) {
    CellKind want = g[c] == CellKind::Source ? CellKind::DirichletObstacle : g[c];
    // A free cell isolated by four Neumann neighbours is the same circuit as a Neumann cell.
    if (want == CellKind::Free && d[c] == CellKind::NeumannObstacle) {
      const Index x = c % 16, y = c / 16;
      const bool enclosed = x > 0 && x < 15 && y > 0 && y < 15 && g[c - 1] == CellKind::NeumannObstacle &&
                            g[c + 1] == CellKind::NeumannObstacle && g[c - 16] == CellKind::NeumannObstacle &&
                            g[c + 16] == CellKind::NeumannObstacle;
      EXPECT_TRUE(enclosed) << "cell " << c;
      continue;
    }
    EXPECT_EQ(d[c], want) << "cell " << c;
  }
}

TEST(CosimDecode, RejectsPortsNoChipProduces) {
  Grid g(GridShape({8, 8}));
  g[9] = CellKind::Goal;
  Ports p = ports_of(g);
  EXPECT_NO_THROW(AnalogEngine::decode(8, 8, p.hi, p.lo, p.h, p.v));
  Ports both = p;
  both.hi[9] = 1;  // clamped high and low
  EXPECT_THROW(AnalogEngine::decode(8, 8, both.hi, both.lo, both.h, both.v), Error);
  Ports off = p;
  off.h[3] = 0;  // a channel off between two free cells
  try {
    AnalogEngine::decode(8, 8, off.hi, off.lo, off.h, off.v);
    ADD_FAILURE() << "an off channel between free cells was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("h_edge_en bit 3"), std::string::npos) << e.what();
  }
  Ports on = ports_of([] {
    Grid n(GridShape({8, 8}));
    n[20] = CellKind::NeumannObstacle;
    return n;
  }());
  on.v[20] = 1;  // a channel into a Neumann cell switched on: cell 20 no longer isolated
  on.v[28] = 1;
  EXPECT_THROW(AnalogEngine::decode(8, 8, on.hi, on.lo, on.h, on.v), Error);
  EXPECT_THROW(AnalogEngine::decode(8, 8, p.hi, p.lo, p.h, std::vector<std::uint8_t>(3)), Error);
}

TEST(CosimDac, Mappings) {
  for (const char* name : {"2um", "65nm"}) {
    emulator::EmulatorParams p;
    p.process = emulator::process_preset(name);
    EXPECT_DOUBLE_EQ(gate_dac_volt(p, 255), p.process.v_gate_volt) << name;
    EXPECT_DOUBLE_EQ(clamp_dac_volt(p, 1023), p.process.v_high_volt) << name;
    EXPECT_NEAR(clamp_dac_volt(p, 341), p.process.v_high_volt / 3.0, 1e-15) << name;
    EXPECT_THROW(gate_dac_volt(p, 0), InputError);
    EXPECT_THROW(gate_dac_volt(p, 256), InputError);
    EXPECT_THROW(clamp_dac_volt(p, 0), InputError);
    EXPECT_THROW(clamp_dac_volt(p, 1024), InputError);
    // Code 1 still conducts at V_s = V_high with a 4-sigma-high threshold.
    const double w = emulator::channel_w_um(p.process, p.body_effect);
    const double sigma = p.process.a_vt_volt_um / std::sqrt(w * p.process.l_um);
    const double vov_top = gate_dac_volt(p, 1) - p.process.v_high_volt -
                           emulator::threshold_volt(p.process, p.body_effect, p.process.v_high_volt) -
                           4.0 * sigma;
    EXPECT_GT(vov_top, 0.0) << name;
    // Conductance ratio: affine in the code, increasing, 1 at 255.
    const double r1 = gate_dac_conductance_ratio(p, 1), r255 = gate_dac_conductance_ratio(p, 255);
    EXPECT_DOUBLE_EQ(r255, 1.0);
    EXPECT_NEAR(gate_dac_conductance_ratio(p, 128), r1 + (r255 - r1) * 127.0 / 254.0, 1e-12) << name;
    EXPECT_GT(r1, 0.0);
  }
  emulator::EmulatorParams low;
  low.process.v_gate_volt = 1.5;  // below V_high + Vt(V_high): no DAC range
  EXPECT_THROW(gate_dac_zero_volt(low), InputError);
}

TEST(CosimDac, SarSearchIsFloor) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-0.1, 1.1);
  for (unsigned bits : {6u, 8u, 10u, 12u, 14u}) {
    for (int i = 0; i < 2000; ++i) {
      const double v = u(rng), vh = 0.8;
      const double x = v / vh * (1u << bits);
      if (std::fabs(x - std::round(x)) < 1e-6) continue;  // boundaries: the comparison decides
      const long want = std::clamp<long>(static_cast<long>(std::floor(x)), 0, (1l << bits) - 1);
      EXPECT_EQ(static_cast<long>(ideal_adc_code(v, vh, bits)), want) << v << " " << bits;
    }
    // On a boundary the comparator's >= keeps the code.
    EXPECT_EQ(ideal_adc_code(sar_dac_volt(0.8, 37, bits), 0.8, bits), 37u);
  }
}

// Programming obstacles into an array at V_high (no goal) is an equilibrium chain: no CVODE run.
// An emulator that integrates every interval exactly must end within the shortcut's 1e-9 V budget,
// also after the goal writes that end the chain.
TEST(CosimEngine, EquilibriumShortcutMatchesExactIntegration) {
  emulator::EmulatorParams p;
  p.ideal_clamps = true;
  AnalogEngine e(16, 16, 12, p, std::nullopt, 0.0, false);
  emulator::Emulator exact(Grid(GridShape({16, 16})), p);
  exact.set_gate_voltage(gate_dac_volt(p, 128));
  const double t_up = 2e-6;  // power-up: the all-free array charges to V_high
  e.advance(t_up);
  exact.advance_to(t_up);
  ASSERT_TRUE(e.emulator().quiescent());
  Grid g = generate_random({16, 16}, 0.2, 4);
  Grid cur(GridShape({16, 16}));
  double t = t_up;
  const std::uint64_t integ0 = e.stats().integrations;
  for (Index word = 0; word < 32; ++word) {
    for (Index i = 0; i < 8; ++i) cur[word * 8 + i] = g[word * 8 + i];
    t += 40e-9;  // CELL_ADDR + CELL_DATA at 100 MHz
    e.configure(t, cur, 128, 1023);
    exact.advance_to(t);
    exact.reconfigure(cur);
  }
  EXPECT_EQ(e.stats().integrations, integ0) << "obstacles into a settled array need no integration";
  EXPECT_LT(e.time_s(), t) << "the emulator lags at the chain's start";
  cur[5 + 16 * 5] = CellKind::Goal;
  t += 40e-9;
  e.configure(t, cur, 128, 1023);
  EXPECT_DOUBLE_EQ(e.time_s(), t) << "a goal moves the array: applied at its time";
  exact.advance_to(t);
  exact.reconfigure(cur);
  t += 50e-9;
  e.advance(t);
  exact.advance_to(t);
  const std::vector<double> a = e.emulator().voltages(), b = exact.voltages();
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::fabs(a[i] - b[i]));
  EXPECT_LT(worst, 1e-6) << "shortcut vs exact integration (CVODE tolerances dominate)";
  EXPECT_GT(e.stats().integrations, integ0);
}

TEST(CosimEngine, HoldAndCompare) {
  emulator::EmulatorParams p;
  p.ideal_clamps = true;
  AnalogEngine e(8, 8, 10, p, std::nullopt, 0.0, true);
  Grid g(GridShape({8, 8}));
  g[9] = CellKind::Goal;
  e.configure(1e-9, g, 255, 1023);
  e.hold(3e-6, 10);
  const double v = e.emulator().voltage(10);
  EXPECT_DOUBLE_EQ(e.held_volt(), v);
  const unsigned code = ideal_adc_code(v, e.v_high_volt(), 10);
  EXPECT_TRUE(e.compare(code));
  EXPECT_FALSE(e.compare(code + 1));
  ASSERT_EQ(e.samples().size(), 1u);
  EXPECT_EQ(e.samples()[0].node, 10);
  EXPECT_THROW(e.hold(4e-6, 64), Error);
  AnalogEngine off(8, 8, 10, p, std::nullopt, 0.01, false);  // 10 mV comparator offset
  off.configure(1e-9, g, 255, 1023);
  off.hold(3e-6, 10);
  EXPECT_FALSE(off.compare(ideal_adc_code(off.held_volt(), off.v_high_volt(), 10)));
  EXPECT_THROW(AnalogEngine(8, 8, 10, p, std::nullopt, std::nan(""), false), InputError);
}

}  // namespace
}  // namespace hfgrid::cosim

namespace hfgrid::cosim {
namespace {

/// A process preset with ideal clamps.
emulator::EmulatorParams ideal_clamps(const char* process) {
  emulator::EmulatorParams p;
  p.process = emulator::process_preset(process);
  p.ideal_clamps = true;
  return p;
}

// The S/H's kT/C noise is Emulator::sample()'s draw for the held node, sample after sample, and
// none on an ideally clamped node.
TEST(CosimEngine, NoiseIsEmulatorSample) {
  const emulator::EmulatorParams p = ideal_clamps("65nm");
  Grid g(GridShape({8, 8}));
  g[9] = CellKind::Goal;
  AnalogEngine e(8, 8, 12, p, std::uint64_t{42}, 0.0, true);
  e.configure(0.0, g, 255, 1023);
  e.advance(1e-6);
  emulator::Emulator ref = AnalogEngine::replay(e.config_log(), p, 0.0);
  ref.advance_to(1e-6);
  double sum2 = 0.0;
  int n = 0;
  for (int k = 0; k < 200; ++k) {
    const Index node = k % 5 == 0 ? 9 : 20 + k % 30;
    e.hold(1e-6, node);
    const std::vector<double> s = ref.sample(42);
    const SampleRecord& r = e.samples().back();
    EXPECT_NEAR(r.v_held_volt, s[static_cast<std::size_t>(node)], 1e-12) << "sample " << k;
    if (node == 9) {
      EXPECT_EQ(r.v_held_volt, r.v_node_volt) << "an ideal clamp carries no noise";
    } else {
      sum2 += (r.v_held_volt - r.v_node_volt) * (r.v_held_volt - r.v_node_volt), ++n;
    }
  }
  const double sigma = std::sqrt(1.380649e-23 * 300.0 / p.process.c_node_farad);
  EXPECT_NEAR(std::sqrt(sum2 / n), sigma, 0.25 * sigma);
}

// The configuration log keeps only the cells a change set, and a replay of it rebuilds the grid
// of every entry; a single-cell change in the middle of a transient (a sensed obstacle) keeps the
// node voltages and integrates on from there: the engine agrees with an emulator that integrates
// the same sequence of grids on its own (and so does the replay of its log).
TEST(CosimEngine, MidRunSingleCellChangesAreExactAndTheLogKeepsOnlyChanges) {
  // 2um: RC = 0.5 ns, so the 16 x 16 array is still charging when the last change lands at 12 ns
  const emulator::EmulatorParams p = ideal_clamps("2um");
  Grid g0 = generate_random({16, 16}, 0.25, 9);
  g0[20] = CellKind::Goal;
  const Index sensed[] = {100, 101, 117, 200};
  AnalogEngine e(16, 16, 12, p, std::nullopt, 0.0, false);
  emulator::Emulator alone(Grid(GridShape({16, 16})), p);  // the reset state: every cell free
  std::vector<Grid> grids{g0};
  for (Index c : sensed) {
    Grid next = grids.back();
    next[c] = next[c] == CellKind::Free ? CellKind::DirichletObstacle : CellKind::Free;
    grids.push_back(next);
  }
  // The map at t = 0 (the engine's reset DAC codes are replaced before anything integrates), then
  // one single-cell change every 3 ns while the array charges.
  double t = 0.0;
  for (std::size_t k = 0; k < grids.size(); ++k, t += 3e-9) {
    e.configure(t, grids[k], 255, 1023);
    alone.advance_to(t);
    alone.reconfigure(grids[k]);
  }
  e.advance(t);
  alone.advance_to(t);
  ASSERT_FALSE(alone.quiescent()) << "the changes must land in a transient";
  for (Index c = 0; c < 256; ++c)
    EXPECT_NEAR(e.emulator().voltage(c), alone.voltage(c), 1e-9) << "cell " << c;
  const ConfigLog& log = e.config_log();
  ASSERT_EQ(log.changes.size(), grids.size() + 1);  // the reset state, then one entry per grid
  EXPECT_EQ(log.changes[1].cells, cell_changes(Grid(GridShape({16, 16})), g0));
  for (std::size_t k = 2; k < log.changes.size(); ++k) {
    ASSERT_EQ(log.changes[k].cells.size(), 1u) << "entry " << k;
    EXPECT_EQ(log.changes[k].cells[0].cell, sensed[k - 2]);
    EXPECT_EQ(log.grid_at(k), grids[k - 1]) << "entry " << k;
  }
  emulator::Emulator replayed = AnalogEngine::replay(log, p, t);
  replayed.advance_to(t);
  for (Index c = 0; c < 256; ++c)
    EXPECT_NEAR(replayed.voltage(c), alone.voltage(c), 1e-9) << "replay, cell " << c;
  EXPECT_THROW((void)log.grid_at(log.changes.size()), InputError);
  EXPECT_THROW((void)cell_changes(Grid(GridShape({16, 16})), Grid(GridShape({8, 8}))), InputError);
}

}  // namespace
}  // namespace hfgrid::cosim
