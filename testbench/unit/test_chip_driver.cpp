// The host driver on the emulated chip (the real transport: rtl + analog core in SystemC).
//
// One EmulatedChip per process (SystemC elaborates once), so every test of a binary shares one
// chip: 12-bit ADC, linear channels, ideal clamps, kN x kN cells. The file builds twice: with
// HFGRID_CHIP_TEST_ARRAY 16 the driver and field-source tests (a small array reconfigures fast),
// with 64 the street-map tests (settle bound, acceptance sample). Each test reprograms the chip;
// ctest runs each test in its own process; running a binary whole works as well.
//
// References: the chip's own cell memory (read back), the register map's documented causes, the
// digital CHOLMOD solution of the same map with the ghost ring, the emulator's own DC state
// (max_error_to_dc_volt), BFS reachability.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <iostream>
#include <random>

#include "hfgrid/chip/array_map.h"
#include "hfgrid/chip/driver.h"
#include "hfgrid/chip/field_source.h"
#include "hfgrid/chip/scenarios.h"
#include "hfgrid/core/field.h"
#include "hfgrid/core/grid_algorithms.h"
#include "hfgrid/core/map_io.h"
#include "hfgrid/cosim/dac_mapping.h"
#include "hfgrid/cosim/emulated_chip.h"
#include "hfgrid/planner/planner.h"
#include "hfgrid/planner/scenario_runner.h"
#include "hfgrid/rtl/register_map.h"

namespace hfgrid {
namespace {

namespace rm = rtl::regmap;
constexpr unsigned kN = HFGRID_CHIP_TEST_ARRAY;
constexpr Index kCells = Index{kN} * kN;

struct Bench {
  cosim::EmulatedChip chip;
  ChipDriver drv{chip, &chip};
  ChipAnalogSpec spec;
  explicit Bench(const cosim::CosimConfig& cfg) : chip(cfg) {
    drv.set_gate_dac(255);  // the preset's R_on (dac_mapping.h)
    spec.r_on_ohm = cfg.analog.process.r_on_ohm;
    spec.c_node_farad = cfg.analog.process.c_node_farad;
    spec.r_switch_ohm = 0.0;
    spec.clock_hz = cfg.clock_hz;
  }
};

Bench& bench() {
  static Bench b([] {
    cosim::CosimConfig cfg;
    cfg.array = kN;
    cfg.adc_bits = 12;
    cfg.analog.ideal_clamps = true;
    return cfg;
  }());
  return b;
}

#if HFGRID_CHIP_TEST_ARRAY == 16
TEST(ChipDriver, IdentifiesTheChip) {
  const ChipInfo& i = bench().drv.info();
  EXPECT_EQ(i.id, rm::kIdValue);
  EXPECT_EQ(i.version >> 16, rm::kVersionValue >> 16);
  EXPECT_EQ(i.width, kN);  // the configuration the chip was built with
  EXPECT_EQ(i.height, kN);
  EXPECT_EQ(i.adc_bits, 12u);
  EXPECT_EQ(i.fifo_depth, rm::kFifoDepth);
  EXPECT_EQ(i.cells_per_word, 8u);
  EXPECT_TRUE(i.neumann && i.burst && i.descent && i.fixed_ring);
}

TEST(ChipDriver, CellsReadBackAsProgrammed) {
  Bench& b = bench();
  std::mt19937_64 rng(3);
  std::vector<CellKind> cells(kCells);
  for (auto& c : cells) c = static_cast<CellKind>(rng() % kCellKindCount);
  b.drv.program(cells);  // verify_cells reads them back too
  EXPECT_EQ(b.drv.read_cells(), cells);
  b.drv.clear();
  for (CellKind k : b.drv.read_cells()) EXPECT_EQ(k, CellKind::Free);
}

TEST(ChipDriver, SlaveErrorsAreDecodedAndTheChipAnswersAfterwards) {
#if defined(__SANITIZE_ADDRESS__)
  // SystemC 2.3's QuickThreads coroutines switch stacks without telling ASan, so an exception
  // thrown on the main thread after sc_start() trips a false stack-buffer-overflow report in
  // __asan_handle_no_return (google/sanitizers#189; Debian's libsystemc has no fiber hooks).
  // The test runs in the ordinary build; the sanitizer build cannot judge it.
  GTEST_SKIP() << "exceptions after sc_start() are not judged by ASan (google/sanitizers#189)";
#endif
  Bench& b = bench();
  b.drv.clear();  // no goal: CTRL.SETTLE is rejected with NO_GOAL
  try {
    b.drv.settle(100);
    FAIL() << "a settle without a goal must raise PSLVERR";
  } catch (const ChipBusError& e) {
    EXPECT_EQ(e.error_flags(), rm::error::kNoGoal);
    EXPECT_EQ(e.error_addr(), rm::kCtrl);
    EXPECT_NE(std::string(e.what()).find("NO_GOAL"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("CTRL"), std::string::npos) << e.what();
  }
  try {
    b.drv.set_gate_dac(0);
    FAIL() << "GATE_DAC 0 must raise PSLVERR";
  } catch (const ChipBusError& e) {
    EXPECT_EQ(e.error_flags(), rm::error::kCode);
    EXPECT_NE(std::string(e.what()).find("GATE_DAC"), std::string::npos) << e.what();
  }
  EXPECT_THROW(b.drv.set_settle_cycles(1u << 24), ChipBusError);
  EXPECT_THROW(b.drv.convert(kCells), InputError);  // caught on the host, no transfer
  // the driver cleared ERROR: the chip works
  EXPECT_EQ(b.chip.read(rm::kError).data, 0u);
  b.drv.set_gate_dac(255);
  std::vector<CellKind> cells(kCells, CellKind::Free);
  cells[100] = CellKind::Goal;
  b.drv.program(cells);
  EXPECT_EQ(b.drv.settle(500), 500u);
  EXPECT_EQ(b.drv.convert(100), 0u);  // the goal is at ground
}

// The programming model (docs/chip.md): one APPLY per map settles to the same node voltages and
// codes as an APPLY after every CELL_DATA word (the array passing through every half-written map,
// as a chip without the shadow memory would), on a map with Dirichlet and Neumann obstacles;
// floating Neumann pockets (no goal, no ring: their charge depends on the history) are left out.
// The reference for "settled" is each run's own DC point (max_error_to_dc_volt).
TEST(ChipDriver, OneApplyPerMapSettlesLikeAnApplyAfterEveryWord) {
  Bench& b = bench();
  std::mt19937_64 rng(17);
  Grid g(GridShape({Index{kN}, Index{kN}}));
  for (Index c = 0; c < g.size(); ++c) {
    const auto r = rng() % 10;
    g[c] = r < 2 ? CellKind::DirichletObstacle : r < 3 ? CellKind::NeumannObstacle : CellKind::Free;
  }
  g[3 + kN * 4] = CellKind::Goal;
  g[12 + kN * 11] = CellKind::Goal;
  const std::vector<CellKind>& cells = g.cells();
  const std::uint64_t cycles = settle_bound(cells, kN, kN, b.spec, 12).cycles;
  ChipDriverParams every;
  every.apply_every_word = true;
  ChipDriver per_word(b.chip, &b.chip, every);
  struct Run {
    std::vector<double> volts;
    std::vector<std::uint32_t> codes;
    std::uint64_t reconfigurations = 0;
  };
  auto run = [&](ChipDriver& drv) {
    drv.clear();
    b.chip.run_cycles(3000);  // the cleared array at rest before the map goes in
    const std::uint64_t r0 = b.chip.engine().stats().reconfigurations;
    drv.program(cells);
    Run out;
    out.reconfigurations = b.chip.engine().stats().reconfigurations - r0;
    drv.settle(cycles);
    EXPECT_LE(b.chip.max_error_to_dc_volt(),
              0.5 * cosim::clamp_dac_volt(b.chip.engine().params(), 1023) / 4096.0);
    out.volts = b.chip.node_voltages();
    out.codes = drv.read_all();
    return out;
  };
  const Run slow = run(per_word);
  const Run fast = run(b.drv);
  // one word at a time: one reconfiguration per word that changed the array; at once: one
  EXPECT_EQ(fast.reconfigurations, 1u);
  EXPECT_GT(slow.reconfigurations, 10u);
  // cells whose free component touches a goal or the ring (the rest float under Neumann walls)
  const std::vector<Index> comp = free_components(g).label;
  std::vector<bool> live_comp(static_cast<std::size_t>(g.size()) + 1, false);
  for (Index c = 0; c < g.size(); ++c) {
    const Index x = c % kN, y = c / kN;
    const bool border = x == 0 || y == 0 || x == kN - 1 || y == kN - 1;
    if (comp[static_cast<std::size_t>(c)] >= 0 && (g[c] == CellKind::Goal || border))
      live_comp[static_cast<std::size_t>(comp[static_cast<std::size_t>(c)])] = true;
  }
  const double lsb = cosim::clamp_dac_volt(b.chip.engine().params(), 1023) / 4096.0;
  int compared = 0;
  for (Index c = 0; c < g.size(); ++c) {
    const Index k = comp[static_cast<std::size_t>(c)];
    if (is_blocked(g[c]) || k < 0 || !live_comp[static_cast<std::size_t>(k)]) continue;
    const auto i = static_cast<std::size_t>(c);
    EXPECT_LE(std::fabs(fast.volts[i] - slow.volts[i]), lsb) << "cell " << c;
    EXPECT_LE(std::abs(static_cast<int>(fast.codes[i]) - static_cast<int>(slow.codes[i])), 1) << "cell " << c;
    ++compared;
  }
  EXPECT_GT(compared, static_cast<int>(kCells) / 2);
}

TEST(ChipDriver, BurstSingleAndDescentAgree) {
  Bench& b = bench();
  std::vector<CellKind> cells(kCells, CellKind::Free);
  cells[4 + kN * 7] = CellKind::Goal;
  for (unsigned y = 2; y < 13; ++y) cells[10 + kN * y] = CellKind::DirichletObstacle;
  b.drv.program(cells);
  b.drv.settle(settle_bound(cells, kN, kN, b.spec, 12).cycles);
  const auto all = b.drv.read_all();
  for (Index node : {Index{0}, Index{4 + kN * 8}, Index{11 + kN * 7}, kCells - 1})
    EXPECT_EQ(b.drv.convert(node), all[static_cast<std::size_t>(node)]) << node;
  const auto part = b.drv.burst(3, 5, 9, 7);
  ASSERT_EQ(part.size(), 21u);
  for (unsigned y = 5; y <= 7; ++y)
    for (unsigned x = 3; x <= 9; ++x) EXPECT_EQ(part[(x - 3) + 7 * (y - 5)], all[x + kN * y]);
  // a descent step picks the lowest enterable neighbour, ties to the lowest index
  const Index c = 6 + kN * 9;
  const DescentStep st = b.drv.descend(c);
  const Index nb[4] = {c - kN, c - 1, c + 1, c + kN};
  Index best = c;
  for (Index n : nb)
    if (!is_blocked(cells[static_cast<std::size_t>(n)]) &&
        (best == c || all[static_cast<std::size_t>(n)] < all[static_cast<std::size_t>(best)]))
      best = n;
  EXPECT_EQ(st.next, best);
  EXPECT_EQ(st.centre_code, all[static_cast<std::size_t>(c)]);
  EXPECT_TRUE(st.lower);
}

TEST(ChipFieldSource, CodesMatchTheDigitalSolutionOfTheMapAlone) {
  // a 13x10 map on the 16x16 array (padding): within 1 LSB of the digital solve of the map with
  // its own ghost ring, quantised (linear model, ideal clamps)
  Bench& b = bench();
  ChipFieldSource src(b.drv, ChipFieldParams{b.spec});
  Grid map(GridShape({Index{13}, Index{10}}));
  std::mt19937_64 rng(8);
  for (Index c = 0; c < map.size(); ++c)
    map[c] = rng() % 5 == 0 ? CellKind::DirichletObstacle : CellKind::Free;
  map.set(std::vector<Index>{3, 3}, CellKind::Goal);
  map.set(std::vector<Index>{10, 7}, CellKind::Goal);
  for (CellKind obstacle : {CellKind::DirichletObstacle, CellKind::NeumannObstacle}) {
    const ChipReadout r = src.settle_and_read(map, obstacle);
    Grid g = map;
    g.set_obstacle_kind(obstacle);
    const Field ref = compute_field(g, BoundaryMix::Given, 1.0, Method::Cholmod).field;
    const std::vector<Index> comp = free_components(g).label;
    for (Index c = 0; c < map.size(); ++c) {
      if (is_blocked(g[c])) continue;
      // Neumann pockets with no goal and no ring float: their readout is meaningless
      bool live = obstacle == CellKind::DirichletObstacle;
      for (Index d = 0; d < map.size() && !live; ++d)
        live = comp[static_cast<std::size_t>(d)] == comp[static_cast<std::size_t>(c)] &&
               (g[d] == CellKind::Goal || d % 13 == 0 || d % 13 == 12 || d < 13 || d >= 13 * 9);
      if (!live) continue;
      const double ideal = std::min(4095.0, std::floor(4096.0 * ref.phi(c)));
      EXPECT_LE(std::abs(static_cast<double>(r.codes[static_cast<std::size_t>(c)]) - ideal), 1.0)
          << to_string(obstacle) << " cell " << c;
    }
  }
}

TEST(ChipFieldSource, DescentUnitReachesOrSaysWhy) {
  Bench& b = bench();
  ChipFieldParams fp{b.spec};
  fp.plateau_search_cells = 2;  // the corridor's top-code plateau is a few cells long
  ChipFieldSource src(b.drv, fp);
  // a 1-wide corridor from the goal at x = 1 to the map's east border (the ring at x = 16): the
  // Dirichlet field falls like exp(-1.317 d) from both ends (docs/planner.md, w = 1), below one
  // LSB of 12 bits ~7 cells from each; the Neumann field falls linearly from the ring to the goal
  Grid map(GridShape({Index{16}, Index{3}}), CellKind::DirichletObstacle);
  for (Index x = 1; x <= 15; ++x) map.set(std::vector<Index>{x, 1}, CellKind::Free);
  map.set(std::vector<Index>{1, 1}, CellKind::Goal);
  const ChipReadout rd = src.settle_and_read(map, CellKind::DirichletObstacle);
  const ChipDescentPath far = src.follow_descent(map, rd, {13, 1});
  EXPECT_FALSE(far.reached);
  EXPECT_TRUE(far.saturated);
  EXPECT_NE(far.reason.find("below one LSB"), std::string::npos) << far.reason;
  const ChipDescentPath near = src.follow_descent(map, rd, {5, 1});
  EXPECT_TRUE(near.reached) << near.reason;
  EXPECT_EQ(near.cells.size(), 5u);  // (5,1) .. (1,1)
  // the Neumann field of the same corridor falls linearly: every start arrives
  const ChipReadout rn = src.settle_and_read(map, CellKind::NeumannObstacle);
  for (Index x : {Index{14}, Index{8}, Index{2}}) {
    const ChipDescentPath p = src.follow_descent(map, rn, {x, 1});
    EXPECT_TRUE(p.reached) << x << ": " << p.reason;
    EXPECT_EQ(p.length_cells, static_cast<double>(x - 1));  // straight down the corridor
  }
}

TEST(ChipFieldSource, MixedFieldFromTwoSettlesPlansAroundAnObstacle) {
  Bench& b = bench();
  ChipFieldSource src(b.drv, ChipFieldParams{b.spec});
  Grid map(GridShape({Index{16}, Index{16}}));
  for (Index y = 3; y < 13; ++y) map.set(std::vector<Index>{8, y}, CellKind::DirichletObstacle);
  Planner pl;
  pl.set_grid(map);
  pl.set_goals(std::vector<Coord>{Coord{13, 8}});
  pl.set_boundary(BoundaryMix::Mixed, 0.5);
  pl.set_field(src.field(pl.grid(), BoundaryMix::Mixed, 0.5));
  ASSERT_EQ(src.readouts().size(), 2u);
  EXPECT_EQ(src.readouts()[0].obstacle, CellKind::DirichletObstacle);
  EXPECT_EQ(src.readouts()[1].obstacle, CellKind::NeumannObstacle);
  const PlanResult r = pl.plan(Coord{3, 8});
  EXPECT_TRUE(r.reached) << r.reason;
  // the path must go around the wall (rows 3..12 at x = 8): it passes x = 8 above or below it
  bool around = false;
  for (Index i = 0; i < r.path.size(); ++i)
    around |=
        std::abs(r.path.point(i)[0] - 8.0) < 0.5 && (r.path.point(i)[1] < 2.5 || r.path.point(i)[1] > 12.5);
  EXPECT_TRUE(around);
}

#endif  // 16

#if HFGRID_CHIP_TEST_ARRAY == 64
double lsb_volt() { return bench().chip.engine().lsb_volt(); }

Grid street_map(const char* name) {
  return downscale_any_blocked(read_movingai_map(std::string(HFGRID_MOVINGAI_DIR) + "/" + name), 4);
}

// the first free cell in raster order from (x, y)
Coord free_near(const Grid& g, Index x, Index y) {
  for (Index i = x + g.shape().extent(0) * y; i < g.size(); ++i)
    if (!is_blocked(g[i])) return g.shape().coord(i);
  throw Error("no free cell");
}

// The settle time the driver chooses is never early. The run of a scenario set: the map is
// settled with its goal at A; the goal moves to B (two CELL_DATA words; the array starts from the
// old field, far from the new one near A and B); settle for the bound and read; settle 8x as long
// again and read: the codes are identical, and the emulator's state was within half an LSB of its
// DC solution at the interrupt, as the emulator run alone says. From the same start a tenth of
// the bound leaves the array visibly unsettled (the comparison can fail).
void check_settle_not_early(const Grid& map, const Coord& a, const Coord& b_goal, CellKind obstacle,
                            bool check_early) {
  Bench& b = bench();
  auto image = [&](const Coord& goal) {
    Grid g = map;
    g.set_obstacle_kind(obstacle);
    g.set(goal, CellKind::Goal);
    return place_on_array(g, kN, kN);
  };
  const std::vector<CellKind> at_a = image(a), at_b = image(b_goal);
  const SettleBound bound = settle_bound(at_b, kN, kN, b.spec, 12);
  const std::uint64_t long_settle = 8 * std::max(bound.cycles, settle_bound(at_a, kN, kN, b.spec, 12).cycles);
  b.drv.program(at_a);
  b.drv.settle(long_settle);
  EXPECT_LE(b.drv.program(at_b), 2u);
  b.drv.settle(bound.cycles);
  const double err_v = b.chip.max_error_to_dc_volt();
  // the emulator on its own (a fresh run of the same configuration log): within half an LSB from
  const double t_alone_s = b.chip.standalone_settling_time_s(0.5 * lsb_volt(), b.chip.sim_time_s() + 1e-3);
  EXPECT_LE(t_alone_s, b.chip.sim_time_s()) << "the interrupt came before the array was within 1/2 LSB";
  const auto first = b.drv.read_all();
  b.drv.settle(long_settle);
  const auto later = b.drv.read_all();
  EXPECT_LT(err_v, 0.5 * lsb_volt()) << "after the bound of " << bound.cycles << " cycles";
  Index differ = 0;
  for (std::size_t i = 0; i < first.size(); ++i) differ += first[i] != later[i];
  EXPECT_EQ(differ, 0) << "codes read after the bound (" << bound.cycles << " cycles, tau " << bound.tau_s
                       << " s) differ from those after 9x as long";
  std::cerr << "settle bound " << bound.cycles << " cycles (tau " << bound.tau_s * 1e9 << " ns, lambda_min "
            << bound.lambda_min << "): error " << err_v / lsb_volt() << " LSB at the interrupt\n";
  if (!check_early) return;
  // sensitivity: a tenth of the bound from the same start is visibly early
  b.drv.program(at_a);
  b.drv.settle(long_settle);
  b.drv.program(at_b);
  b.drv.settle(std::max<std::uint64_t>(1, bound.cycles / 10));
  const double early_err_v = b.chip.max_error_to_dc_volt();
  EXPECT_GT(early_err_v, 0.5 * lsb_volt()) << "a tenth of the bound (" << bound.cycles / 10 << " cycles)";
  std::cerr << "  and " << early_err_v / lsb_volt() << " LSB after a tenth of it\n";
}

TEST(ChipDriver, SettleBoundIsNeverEarlyOnAStreetMapNeumann) {
  const Grid m = street_map("Berlin_1_256.map");
  check_settle_not_early(m, free_near(m, 2, 2), free_near(m, 50, 58), CellKind::NeumannObstacle, true);
}

TEST(ChipDriver, SettleBoundIsNeverEarlyOnAStreetMapDirichlet) {
  const Grid m = street_map("Milan_2_256.map");
  // Dirichlet fields settle within a few clock cycles at 100 MHz (tau ~ 10 ns): the two CELL_DATA
  // transfers of the goal move already take longer than a tenth of the bound, so no early check
  check_settle_not_early(m, free_near(m, 2, 2), free_near(m, 40, 40), CellKind::DirichletObstacle, false);
}

// Acceptance sample of planning through the chip (docs/chip-driver.md): linear model, 12-bit ADC, k = 0, the
// four street maps scaled to 64x64; a seeded sample of scenarios per map. Every scalable query reaches the
// goal, and the chip's field guides it (field_guided: no top-code plateau of more than 64 cells at the start)
// wherever the exact field resolves the start: where the digital wide-exponent field has
// 1 - phi_N >= 2 LSB at the start. A query the field does not guide must be one the digital
// field says an LSB cannot resolve (1 - phi_N < 2 LSB): a failure explained by resolution only.
class ChipAcceptance : public ::testing::TestWithParam<const char*> {};

TEST_P(ChipAcceptance, StreetMapSampleK0Reaches) {
  Bench& b = bench();
  ChipFieldSource src(b.drv, ChipFieldParams{b.spec});
  const std::string base = std::string(HFGRID_MOVINGAI_DIR) + "/" + GetParam() + ".map";
  const Grid fine = read_movingai_map(base);
  const auto all = read_scenarios(base + ".scen");
  std::vector<Scenario> chosen;
  for (std::size_t i : sample_scenarios(all.size(), 5, 2026)) chosen.push_back(all[i]);
  const ChipScenarioReport rep = run_chip_scenarios(src, fine, chosen, base + ".scen", 4,
                                                    BoundaryMix::Neumann, {0.0}, ChipPathMode::Streamline);
  ASSERT_EQ(rep.runs.size(), 1u);
  EXPECT_GE(rep.runs[0].planned, 2) << "too few scalable scenarios in the sample";
  const double two_lsb = 2.0 / 4096.0;
  for (const auto& r : rep.runs[0].results) {
    EXPECT_TRUE(r.reached) << "line " << r.scenario.line << ": " << r.reason;
    Planner pl;  // the digital reference on the same scaled map
    pl.set_grid(downscale_any_blocked(fine, 4));
    pl.set_goals({r.goal});
    pl.set_boundary(BoundaryMix::Neumann, 0.5);
    pl.compute_field();
    EXPECT_TRUE(pl.plan(r.start).reached) << "line " << r.scenario.line;
    const double u = pl.field().value(pl.grid().shape().index(r.start)).to_double();
    if (u >= two_lsb) {
      EXPECT_TRUE(r.field_guided) << "line " << r.scenario.line << ", 1 - phi_N = " << u << ": " << r.reason;
    }
    if (!r.field_guided) {
      EXPECT_LT(u, two_lsb) << "line " << r.scenario.line << ": " << r.reason;
    }
    std::cerr << GetParam() << " line " << r.scenario.line << ": 1 - phi_N(start) = " << u << " ("
              << u * 4096.0 << " LSB), " << (r.field_guided ? "field-guided" : r.reason) << ", top plateau "
              << r.top_plateau_cells << " cells, escapes " << r.escapes << "\n";
  }
}

INSTANTIATE_TEST_SUITE_P(StreetMaps, ChipAcceptance,
                         ::testing::Values("Berlin_1_256", "Boston_2_256", "Denver_2_256", "Milan_2_256"));

#endif  // 64

}  // namespace
}  // namespace hfgrid
