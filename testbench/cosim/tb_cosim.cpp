// Co-simulation testbench: the emulated chip (rtl + analog core) driven through its APB bus
// transport, scored against independent references (scoreboard.h). One scenario per process
// (SystemC elaborates one design per process); exit 0 when every check passed, 1 when one
// failed, 2 on bad arguments.
//
//   tb_cosim --scenario scoreboard|realistic|modes|bus|vcd|tlm|tlm-platform [--array 16|64|100|128|256]
//            [--adc-bits B] [--mode time|cycle] [--bc dirichlet|neumann] [--model linear|mosfet]
//            [--process 2um|65nm] [--mismatch SEED] [--noise SEED] [--finite-clamps] [--seed N]
//            [--max-lsb L] [--map FILE.map] [--vcd FILE] [--samples-out FILE] [--host-bus apb|tlm]
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "bus_transcript.h"
#include "checker.h"
#include "chip_ops.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/map_generator.h"
#include "hfgrid/core/map_io.h"
#include "hfgrid/core/process.h"
#include "hfgrid/cosim/dac_mapping.h"
#include "hfgrid/cosim/emulated_chip.h"
#include "hfgrid/rtl/built_chips.h"
#include "hfgrid/rtl/register_map.h"
#include "network_dc.h"
#include "private_temp.h"
#include "scoreboard.h"
#include "tlm_platform.h"

namespace {

using namespace hfgrid;
namespace rm = rtl::regmap;

struct Options {
  std::string scenario = "scoreboard";
  unsigned array = 16, bits = 12;
  unsigned adcs = 1;  ///< SAR converters working in parallel
  std::string mode = "time", bc = "dirichlet", model = "linear", process = "2um";
  long long mismatch = -1, noise = -1;
  bool finite_clamps = false;
  std::string clamp_topology = emulator::to_string(emulator::EmulatorParams{}.clamp_topology);
  unsigned long seed = 1;
  double max_lsb = 1.0;
  unsigned gate_code = 0;  ///< 0: 255, but 1 for the 16x16 scoreboard (at R_on 16x16 settles in ~4 cycles)
  std::string vcd, samples_out;
  std::string host_bus = "apb";  ///< EmulatedChip's path to the registers (CosimConfig::host_bus)
  std::string transcript_out;    ///< the transcript scenario's output file
  std::string map;  ///< a MovingAI map of exactly array x array cells instead of the scenario map
};

using tb::Checker;

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

cosim::CosimConfig make_config(const Options& o) {
  cosim::CosimConfig c;
  c.array = o.array;
  c.adc_bits = o.bits;
  c.adc_lanes = o.adcs;
  c.mode = cosim::parse_step_mode(o.mode);
  c.analog.process = emulator::process_preset(o.process);
  c.analog.model = emulator::parse_channel_model(o.model);
  c.analog.ideal_clamps = !o.finite_clamps;
  c.analog.clamp_topology = emulator::parse_clamp_topology(o.clamp_topology, "--clamp-topology");
  if (o.mismatch >= 0) c.analog.mismatch_seed = static_cast<std::uint64_t>(o.mismatch);
  if (o.noise >= 0) c.noise_seed = static_cast<std::uint64_t>(o.noise);
  c.record_samples = true;
  c.vcd_path = o.vcd;
  c.host_bus = cosim::parse_host_bus(o.host_bus);
  return c;
}

/// The scenario map: two walls (an L), 2% random obstacles, three goals near fixed fractions of
/// the array; the obstacles made Neumann for --bc neumann. Large free regions keep the slowest
/// mode slow (scattered Dirichlet cells alone would clamp every region to a few RC constants).
/// With --map, the street map instead of the walls and random obstacles (its size must be the
/// array's: no downscaling), with the goals placed the same way.
Grid scenario_map(const Options& o) {
  const Index n = o.array;
  Grid g;
  if (!o.map.empty()) {
    g = read_movingai_map(o.map);
    if (!(g.shape() == GridShape({n, n})))
      throw InputError("--map " + o.map + ": " + g.shape().to_string() + " cells, the array is " +
                       std::to_string(n) + "x" + std::to_string(n));
  } else {
    g = generate_random({n, n}, 0.02, o.seed);
    for (Index x = 0; x < 2 * n / 3; ++x) g[x + n * (n / 3)] = CellKind::DirichletObstacle;
    for (Index y = n / 3; y < n - n / 8; ++y) g[2 * n / 3 + n * y] = CellKind::DirichletObstacle;
  }
  if (o.bc == "neumann") g.set_obstacle_kind(CellKind::NeumannObstacle);
  const double at[3][2] = {{0.25, 0.25}, {0.75, 0.5}, {0.4, 0.8}};
  for (const auto& f : at) {
    const Index x0 = static_cast<Index>(f[0] * static_cast<double>(n)),
                y0 = static_cast<Index>(f[1] * static_cast<double>(n));
    Index best = -1, best_d = 0;
    for (Index c = 0; c < g.size(); ++c) {
      if (g[c] != CellKind::Free) continue;
      const Index d = std::abs(c % n - x0) + std::abs(c / n - y0);
      if (best < 0 || d < best_d) best = c, best_d = d;
    }
    g[best] = CellKind::Goal;
  }
  return g;
}

void write_samples(const std::string& path, const std::vector<cosim::SampleRecord>& s) {
  std::ofstream out(path);
  out.precision(17);
  for (const cosim::SampleRecord& r : s)
    out << r.t_s << " " << r.node << " " << r.v_node_volt << " " << r.v_held_volt << "\n";
  if (!out) throw Error("cannot write " + path);
}

std::vector<cosim::SampleRecord> read_samples(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error("cannot read " + path);
  std::vector<cosim::SampleRecord> s;
  cosim::SampleRecord r;
  while (in >> r.t_s >> r.node >> r.v_node_volt >> r.v_held_volt) s.push_back(r);
  return s;
}

/// Program a map (obstacles applied first, then the goals: the transient starts at the second
/// APPLY), check that an early
/// interrupt is detected as early, settle for long enough, burst-read every node, single
/// conversions, and score. `bound_lsb` < 0: score (a) within 1 LSB (linear, ideal clamps);
/// otherwise report the distribution and check max |e| <= bound_lsb.
/// The grid the analog core decodes from the chip's ports for `g`: a free cell whose four
/// neighbours are Neumann obstacles (inside the array: the ring is never Neumann) is isolated
/// like a Neumann cell and decodes as one (docs/cosim.md, "The analog core").
Grid as_decoded(const Grid& g) {
  const Index w = g.shape().extent(0), h = g.shape().extent(1);
  auto neu = [&](Index x, Index y) {
    return x >= 0 && y >= 0 && x < w && y < h && g[x + w * y] == CellKind::NeumannObstacle;
  };
  Grid out = g;
  for (Index y = 0; y < h; ++y)
    for (Index x = 0; x < w; ++x)
      if (g[x + w * y] == CellKind::Free && neu(x - 1, y) && neu(x + 1, y) && neu(x, y - 1) && neu(x, y + 1))
        out[x + w * y] = CellKind::NeumannObstacle;
  return out;
}

int run_scoreboard(const Options& o, bool realistic) {
  Checker check;
  const auto wall0 = std::chrono::steady_clock::now();
  cosim::EmulatedChip chip(make_config(o));
  const unsigned b = o.bits;
  const Index n = o.array, cells = n * n;
  const double period = chip.clock_period_s();

  // The chip as the host sees it.
  check(tb::reg_read(chip, rm::kId, "ID") == rm::kIdValue, "ID");
  check(tb::reg_read(chip, rm::kCapsArray, "CAPS_ARRAY") ==
            (static_cast<std::uint32_t>(n) | static_cast<std::uint32_t>(n) << 16),
        "CAPS_ARRAY");
  check((tb::reg_read(chip, rm::kCapsAdc, "CAPS_ADC") & 0xFF) == b, "CAPS_ADC bits");
  // Realistic (MOSFET) runs at the preset's gate voltage: a low gate code leaves little overdrive
  // and the channel conductance then varies strongly with the node voltages.
  const unsigned gate = o.gate_code != 0 ? o.gate_code : (n == 16 && !realistic ? 1u : 255u);
  tb::reg_write(chip, rm::kGateDac, gate, "GATE_DAC");  // 255: the preset's R_on
  tb::reg_write(chip, rm::kClampDac, 1023, "CLAMP_DAC");
  tb::reg_write(chip, rm::kIrqEnable, rm::irq::kSettled, "IRQ_ENABLE");
  // Power-up: the all-free array charges from 0 V to V_high through the ring (a few us at 64x64).
  // Programming a settled array is cheap for the analog core (the equilibrium shortcut).
  chip.run_cycles(2000);

  const Grid grid = scenario_map(o);
  Grid no_goals = grid;
  for (Index c = 0; c < cells; ++c)
    if (no_goals[c] == CellKind::Goal) no_goals[c] = CellKind::Free;
  const Grid reset(GridShape({n, n}));
  tb::program_changes(chip, reset, no_goals);
  tb::program_changes(chip, no_goals, grid);
  check(chip.engine().grid() == as_decoded(grid), "the analog core's grid equals the programmed map");
  check(chip.engine().v_gate_volt() == cosim::gate_dac_volt(chip.engine().params(), gate),
        "gate voltage of code " + std::to_string(gate));
  const double lsb = chip.engine().lsb_volt(), tol = 0.5 * lsb;

  // The emulator on its own: from the last configuration change, when is it within half an LSB?
  const double t_alone = chip.standalone_settling_time_s(tol, chip.sim_time_s() + 1e-3);
  if (!check(std::isfinite(t_alone), "the emulator alone settles")) return 1;
  auto cycles_to = [&](double t) {
    return static_cast<std::int64_t>(std::ceil((t - chip.sim_time_s()) / period));
  };
  const std::int64_t needed0 = cycles_to(t_alone);
  std::cout << "map " << n << "x" << n << " " << o.bc << ", " << grid.count(CellKind::Goal) << " goals, "
            << grid.count(CellKind::DirichletObstacle) + grid.count(CellKind::NeumannObstacle)
            << " obstacles; emulator alone within 0.5 LSB (" << fmt(tol * 1e3) << " mV) " << needed0
            << " cycles after the APPLY of the goals\n";

  // A settle that is too short must be seen as too short (the check can fail).
  // (Only for a transient of some length: a Dirichlet array with goals applied to an array at
  // V_high changes only near the goals and can be within half an LSB after a few cycles, where a
  // quarter of the time is no longer resolvably early.)
  if (needed0 >= 64) {
    const auto early = static_cast<std::uint32_t>(needed0 / 4);
    tb::settle(chip, early);
    const double err = chip.max_error_to_dc_volt();
    check(err > tol, "an early interrupt (" + std::to_string(early) + " of " + std::to_string(needed0) +
                         " cycles) is detected: max|v - v_DC| = " + fmt(err) + " V > 0.5 LSB");
    check(chip.sim_time_s() < t_alone, "the early interrupt precedes the emulator's settling time");
  }
  // The settle proper: the emulator's time plus 12.5% and 8 cycles.
  const std::int64_t needed = std::max<std::int64_t>(1, cycles_to(t_alone));
  const auto settle_cycles = static_cast<std::uint32_t>(needed + needed / 8 + 8);
  const std::uint64_t start = tb::settle(chip, settle_cycles);
  check(chip.cycles() == start + settle_cycles + 1,
        "irq at edge t + SETTLE_CYCLES + 1 (" + std::to_string(chip.cycles() - start) + " cycles)");
  const double err = chip.max_error_to_dc_volt();
  check(err <= tol, "settled interrupt: max|v - v_DC| = " + fmt(err) + " V <= 0.5 LSB = " + fmt(tol) + " V");
  check(chip.sim_time_s() >= t_alone, "settled interrupt at " + fmt(chip.sim_time_s()) +
                                          " s, not before the emulator alone settles (" + fmt(t_alone) +
                                          " s)");
  check((tb::reg_read(chip, rm::kStatus, "STATUS") & rm::status::kSettled) != 0, "STATUS.SETTLED");

  // Burst readout of every node.
  const std::uint64_t samples0 = chip.engine().stats().samples, integ0 = chip.engine().stats().integrations;
  const tb::BurstResult burst = tb::burst_readout(chip);
  bool order = burst.node.size() == static_cast<std::size_t>(cells);
  for (std::size_t i = 0; order && i < burst.node.size(); ++i) order = burst.node[i] == i;
  check(order, "burst: every node once, in raster order");
  check(burst.cycles <= static_cast<std::uint64_t>(cells) * (2 + b + 1) + 8,
        "burst: one node every 2 + B + 1 cycles (" + std::to_string(burst.cycles) + " cycles)");
  check(chip.engine().stats().samples - samples0 == static_cast<std::uint64_t>(cells),
        "one S/H sample per node");
  // A second burst: by now the array sits at its DC point (quiescent), so the readout costs no
  // integration at all, and (without noise) reads the same codes.
  const std::uint64_t integ1 = chip.engine().stats().integrations;
  const tb::BurstResult burst2 = tb::burst_readout(chip);
  check(chip.analog().quiescent(), "the array is quiescent after a full readout");
  check(chip.engine().stats().integrations == integ1, "a readout of a quiescent array integrates nothing (" +
                                                          std::to_string(integ1 - integ0) +
                                                          " in the first burst)");
  if (o.noise < 0 && o.adcs == 1) check(burst2.code == burst.code, "second burst = first burst");
  if (o.noise < 0 && o.adcs > 1) {
    // K converters read the array K times sooner, before it is quiescent: the first burst is
    // within the settle tolerance (half an LSB, so one code at most) of the quiescent second one.
    long worst = 0;
    for (std::size_t i = 0; i < burst.code.size() && i < burst2.code.size(); ++i)
      worst =
          std::max(worst, std::labs(static_cast<long>(burst.code[i]) - static_cast<long>(burst2.code[i])));
    check(burst2.code.size() == burst.code.size() && worst <= 1,
          "second burst within one code of the first (" + std::to_string(worst) + ")");
  }

  // Single conversions of a few nodes give the burst's codes (without noise: the array is still).
  for (Index c : {Index{0}, cells / 3, cells / 2 + 5, cells - 1}) {
    const std::uint32_t code = tb::single_conversion(chip, static_cast<std::uint32_t>(c));
    check(chip.last_wait_states() == 2 + b, "ADC_DATA read back-to-back waits 2 + B cycles");
    if (o.noise < 0) check(code == burst.code[static_cast<std::size_t>(c)], "single conversion = burst code");
  }

  // (b) the emulator on its own: the replayed history at every sample instant ...
  std::size_t compared = 0;
  const double replay_diff = tb::replay_max_diff_volt(chip.engine().config_log(), chip.engine().samples(),
                                                      chip.engine().params(), &compared);
  check(compared >= static_cast<std::size_t>(cells), "replay compared every sample");
  std::cout << "emulator alone, replayed history: " << compared
            << " sample instants, max |v_replay - v_core| = " << fmt(replay_diff) << " V\n";
  check(replay_diff <= 1e-6, "emulator alone (replayed history) vs the analog core at " +
                                 std::to_string(compared) + " sample instants: max diff " + fmt(replay_diff) +
                                 " V <= 1e-6 V");
  // ... and the same network settled from its own start, quantised.
  const std::vector<char> scored = tb::scored_cells(grid);
  const std::vector<std::uint32_t> ref_emu =
      tb::reference_codes_emulator(grid, gate, 1023, chip.engine().params(), b, 0.05 * lsb);
  const tb::LsbErrors e_emu = tb::lsb_errors(burst.code, ref_emu, scored);
  std::cout << "vs emulator alone (settled to 0.05 LSB), LSB: " << e_emu.summary() << "\n";
  // (a) the digital reference (CHOLMOD) quantised.
  const std::vector<std::uint32_t> ref_dig =
      tb::reference_codes_cholmod(grid, chip.engine().v_high_volt(), b);
  const tb::LsbErrors e_dig = tb::lsb_errors(burst.code, ref_dig, scored);
  std::cout << "vs CHOLMOD quantised to " << b << " bits, LSB: " << e_dig.summary() << "\n";

  // Against the chip's own network only quantisation (1 LSB) and, with noise, kT/C remain (6 sigma).
  const double sigma_kt_c_volt = std::sqrt(1.380649e-23 * chip.engine().params().process.temperature_kelvin /
                                           chip.engine().params().process.c_node_farad);
  const double bound_same_network = 1.0 + (o.noise >= 0 ? 6.0 * sigma_kt_c_volt / lsb : 0.0);
  // (c) With clamp switches (linear model): the exact DC point of the chip's own network, switch
  // resistances and mismatch included, by CHOLMOD on its nodal equations (network_dc.h), within
  // 1 LSB; and the ideal reference (a) within the bound the switch ratio gives. A clamped node i
  // with switch conductance g_sw and channels g_ij obeys v_i = (g_sw V_s + sum g_ij v_j) /
  // (g_sw + sum g_ij), so |v_i - V_s| <= rho V_high with rho = d g_max / (g_sw + d g_max) (d = 4
  // channels at most, g_max the largest channel conductance); the free cells' difference from the
  // ideal field is harmonic and bounded by its values at the clamped nodes (the discrete maximum
  // principle), so every scored cell is within rho 2^B + 1 LSB. The rail topology's channels end
  // at the rails, not at the clamped nodes: rho = 0 (docs/analog-model.md, "Clamp topology").
  if (o.finite_clamps && o.model == "linear") {
    const emulator::Network& net = chip.engine().emulator().network();
    const std::vector<double> v_dc = test::network_dc_per_cell(net);
    std::vector<std::uint32_t> ref_net(v_dc.size());
    for (std::size_t i = 0; i < v_dc.size(); ++i)
      ref_net[i] = cosim::ideal_adc_code(v_dc[i], chip.engine().v_high_volt(), b);
    const tb::LsbErrors e_net = tb::lsb_errors(burst.code, ref_net, scored);
    std::cout << "vs the network's own DC point (CHOLMOD, switches included), LSB: " << e_net.summary()
              << "\n";
    check(static_cast<double>(e_net.max_abs()) <= bound_same_network,
          "(c) within " + fmt(bound_same_network) + " LSB of the network's own DC point: max " +
              std::to_string(e_net.max_abs()));
    double rho = 0.0;
    if (net.params().clamp_topology == emulator::ClampTopology::Node) {
      double g_max = 0.0;
      for (const auto& ch : net.channels()) g_max = std::max(g_max, net.linear_conductance(ch));
      const double g_sw = 1.0 / net.params().process.r_switch_ohm, d = 4.0;
      rho = d * g_max / (g_sw + d * g_max);
    }
    const double bound_ideal = rho * std::ldexp(1.0, static_cast<int>(b)) + bound_same_network;
    std::cout << "switch-ratio bound vs the ideal reference: rho = " << fmt(rho) << ", " << fmt(bound_ideal)
              << " LSB; measured " << e_dig.max_abs() << " LSB\n";
    // Mismatched channels weigh the mean-value law unequally: the field itself moves (4 LSB at
    // 128 x 128, 12 bits, 2um), which no switch ratio bounds; the check is for matched channels.
    if (o.mismatch < 0)
      check(static_cast<double>(e_dig.max_abs()) <= bound_ideal,
            "(c) within the switch-ratio bound " + fmt(bound_ideal) + " LSB of the ideal reference: max " +
                std::to_string(e_dig.max_abs()));
  }
  if (!realistic && o.finite_clamps) {
    check(o.model == "linear", "scoreboard with --finite-clamps needs --model linear");
    check(e_emu.max_abs() <= 1,
          "(b) within 1 LSB of the emulator alone: max " + std::to_string(e_emu.max_abs()));
  } else if (!realistic) {
    check(o.model == "linear", "scoreboard (a) needs --model linear");
    check(e_dig.max_abs() <= 1, "(a) within 1 LSB of CHOLMOD: max " + std::to_string(e_dig.max_abs()));
    check(e_emu.max_abs() <= 1,
          "(b) within 1 LSB of the emulator alone: max " + std::to_string(e_emu.max_abs()));
  } else {
    check(static_cast<double>(e_dig.max_abs()) <= o.max_lsb, "realistic: max |e| vs CHOLMOD " +
                                                                 std::to_string(e_dig.max_abs()) +
                                                                 " <= " + fmt(o.max_lsb) + " LSB");
    // Against the same (mismatched, MOSFET) network only noise and quantisation remain.
    check(static_cast<double>(e_emu.max_abs()) <= bound_same_network,
          "realistic: max |e| vs the emulator alone " + std::to_string(e_emu.max_abs()) +
              " <= " + fmt(bound_same_network) + " LSB");
  }
  if (!o.samples_out.empty()) write_samples(o.samples_out, chip.engine().samples());
  const cosim::AnalogStats& st = chip.engine().stats();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  std::cout << "cycles " << chip.cycles() << ", sim " << fmt(chip.sim_time_s() * 1e6) << " us, transfers "
            << chip.transfers() << "; analog: " << st.advances << " advances, " << st.integrations
            << " integrations, " << st.reconfigurations << " reconfigurations, " << st.samples << " samples, "
            << st.comparisons << " comparisons; wall " << fmt(wall) << " s\n";
  return check.finish();
}

/// This program's command line for one scenario in a child process, on the map and chip of `o`.
std::vector<std::string> child_args(const char* self, const char* scenario, const Options& o) {
  return {self,
          "--scenario",
          scenario,
          "--array",
          std::to_string(o.array),
          "--adc-bits",
          std::to_string(o.bits),
          "--bc",
          o.bc,
          "--seed",
          std::to_string(o.seed)};
}

/// Runs this program twice, time- and cycle-stepped, and compares every sample instant.
int run_modes(const Options& o, const char* self) {
  Checker check;
  std::vector<std::vector<cosim::SampleRecord>> got;
  for (const char* mode : {"time", "cycle"}) {
    const std::string out =
        (hfgrid::test::process_temp_dir() / (std::string("modes_") + mode + ".txt")).string();
    std::vector<std::string> args = child_args(self, "scoreboard", o);
    args.insert(args.end(), {"--mode", mode, "--samples-out", out});
    const hfgrid::ProcessResult run = hfgrid::run_process(args);
    check(run.ok(), std::string("the ") + mode + "-stepped run passes (" + run.describe() + ")");
    got.push_back(read_samples(out));
    std::remove(out.c_str());
  }
  const auto& t = got[0];
  const auto& c = got[1];
  if (!check(t.size() == c.size() && !t.empty(),
             "both modes sample " + std::to_string(t.size()) + " / " + std::to_string(c.size()) + " times"))
    return 1;
  double worst = 0.0, worst_t = 0.0;
  bool same = true;
  for (std::size_t i = 0; i < t.size(); ++i) {
    same = same && t[i].node == c[i].node && t[i].t_s == c[i].t_s;
    worst = std::max(worst, std::fabs(t[i].v_node_volt - c[i].v_node_volt));
    worst = std::max(worst, std::fabs(t[i].v_held_volt - c[i].v_held_volt));
    worst_t = std::max(worst_t, std::fabs(t[i].t_s - c[i].t_s));
  }
  check(same, "the same node at the same instant in both modes");
  check(worst <= 1e-6, "node voltages at every sample agree within 1e-6 V: max diff " + fmt(worst) + " V");
  std::cout << t.size() << " samples; max |v_time - v_cycle| = " << fmt(worst) << " V\n";
  return check.finish();
}

/// The transport and the chip boundary: bad configurations, register values, PSLVERR, wait
/// states, cycle accounting, DAC mappings, ratiometric ADC, one chip per process.
int run_bus(const Options& o) {
  Checker check;
  auto rejects = [&](cosim::CosimConfig c, const std::string& what, const std::string& expect) {
    try {
      cosim::EmulatedChip chip(c);
      check(false, what + " rejected");
    } catch (const InputError& e) {
      check(std::string(e.what()).find(expect) != std::string::npos,
            what + ": message names " + expect + " (" + e.what() + ")");
    }
  };
  cosim::CosimConfig bad = make_config(o);
  bad.array = 32;
  rejects(bad, "array 32", "array");
  bad = make_config(o), bad.adc_bits = 9;
  rejects(bad, "adc_bits 9", "adc_bits");
  bad = make_config(o), bad.clock_hz = 0.0;
  rejects(bad, "clock 0 Hz", "clock_hz");
  bad = make_config(o), bad.analog.process.c_node_farad = -1.0;
  rejects(bad, "negative node capacitance", "c_node_farad");
  bad = make_config(o), bad.traced_nodes = {static_cast<Index>(o.array) * o.array};
  rejects(bad, "traced node outside the array", "traced node");
  bad = make_config(o), bad.analog.process.v_gate_volt = 1.5;  // above VTO, but no gate DAC range
  rejects(bad, "a gate voltage that leaves the gate DAC no range", "v_gate_volt");
  bad = make_config(o), bad.comparator_offset_volt = std::nan("");
  rejects(bad, "a NaN comparator offset", "comparator_offset_volt");

  auto owner = std::make_unique<cosim::EmulatedChip>(make_config(o));
  cosim::EmulatedChip& chip = *owner;
  const unsigned b = o.bits;
  check(chip.cycles() == 1, "one cycle after the reset release");
  check(tb::reg_read(chip, rm::kId, "ID") == rm::kIdValue, "ID");
  check(tb::reg_read(chip, rm::kVersion, "VERSION") == rm::kVersionValue, "VERSION");
  std::uint64_t c0 = chip.cycles();
  for (int i = 0; i < 10; ++i) tb::reg_read(chip, rm::kId, "ID");
  check(chip.cycles() - c0 == 20,
        "back-to-back reads: 2 cycles each (" + std::to_string(chip.cycles() - c0) + ")");
  c0 = chip.cycles();
  chip.run_cycles(37);
  check(chip.cycles() - c0 == 37, "run_cycles(37)");
  check(!chip.irq(), "no interrupt after reset");
  c0 = chip.cycles();
  check(!chip.wait_irq(50) && chip.cycles() - c0 == 50,
        "wait_irq(50) without an interrupt: false after 50 cycles");

  check(chip.write(rm::kId, 1) == rtl::BusStatus::SlaveError, "write to ID: PSLVERR");
  check(tb::reg_read(chip, rm::kError, "ERROR") == rm::error::kReadOnly, "ERROR.READ_ONLY");
  check(tb::reg_read(chip, rm::kErrorAddr, "ERROR_ADDR") == rm::kId, "ERROR_ADDR");
  tb::reg_write(chip, rm::kError, rm::error::kMask, "ERROR");
  check(!chip.read(0x07C), "read of an unmapped address: PSLVERR");
  check(!chip.read(0x002), "unaligned read: PSLVERR");
  check(chip.write(rm::kCtrl, rm::ctrl::kSettle) == rtl::BusStatus::SlaveError,
        "CTRL.SETTLE without a goal: PSLVERR");
  check((tb::reg_read(chip, rm::kError, "ERROR") & rm::error::kNoGoal) != 0, "ERROR.NO_GOAL");
  check(chip.write(rm::kGateDac, 0) == rtl::BusStatus::SlaveError, "GATE_DAC 0: PSLVERR");
  tb::reg_write(chip, rm::kError, rm::error::kMask, "ERROR");

  // DAC mappings reach the analog core.
  const emulator::EmulatorParams& p = chip.engine().params();
  check(chip.engine().gate_code() == rm::kGateDacReset &&
            chip.engine().v_gate_volt() == cosim::gate_dac_volt(p, rm::kGateDacReset),
        "reset gate code 128 -> V_gate(128)");
  tb::reg_write(chip, rm::kGateDac, 200, "GATE_DAC");
  chip.run_cycles(1);
  check(chip.engine().v_gate_volt() == cosim::gate_dac_volt(p, 200), "GATE_DAC 200 -> V_gate(200)");
  const double g200 = chip.analog().network().linear_conductance(chip.analog().network().channels().front());
  // The level-1 conductance is linear in the overdrive at V_s = V_high / 2.
  const double vmid = emulator::mid_overdrive_volt(p.process, p.body_effect, cosim::gate_dac_volt(p, 200)) /
                      emulator::mid_overdrive_volt(p.process, p.body_effect, p.process.v_gate_volt);
  check(std::fabs(g200 * p.process.r_on_ohm / vmid - 1.0) < 1e-9 &&
            std::fabs(cosim::gate_dac_conductance_ratio(p, 200) - vmid) < 1e-12 && vmid < 1.0 && vmid > 0.0,
        "gate code 200: g = g_on * overdrive ratio " + fmt(vmid) +
            " (linear model): " + fmt(g200 * p.process.r_on_ohm));
  check(cosim::gate_dac_conductance_ratio(p, 255) == 1.0, "gate code 255: the preset's R_on");
  tb::reg_write(chip, rm::kClampDac, 512, "CLAMP_DAC");
  check(std::fabs(chip.engine().v_high_volt() - p.process.v_high_volt * 512.0 / 1023.0) < 1e-15,
        "CLAMP_DAC 512 -> V_high * 512 / 1023");
  // Ratiometric ADC: one free cell next to a goal, the rest free; after settling, conversions equal
  // the ideal B-bit codes of the node voltages at V_high(512).
  Grid g(GridShape({static_cast<Index>(o.array), static_cast<Index>(o.array)}));
  g[static_cast<Index>(o.array) + 1] = CellKind::Goal;
  tb::program_grid(chip, g);
  tb::reg_write(chip, rm::kIrqEnable, rm::irq::kSettled, "IRQ_ENABLE");
  tb::settle(chip, 20000);
  const std::vector<double> v = chip.node_voltages();
  for (std::uint32_t node : {0u, 1u, o.array + 1, o.array + 2, o.array * 3 + 3}) {
    const std::uint32_t code = tb::single_conversion(chip, node);
    check(chip.last_wait_states() == 2 + b,
          "ADC_DATA waits 2 + B cycles (" + std::to_string(chip.last_wait_states()) + ")");
    check(
        code == cosim::ideal_adc_code(v[node], chip.engine().v_high_volt(), b),
        "conversion of node " + std::to_string(node) + " = floor(v / V_high * 2^B): " + std::to_string(code));
  }
  check(tb::single_conversion(chip, o.array + 1) == 0, "the goal converts to 0");
  // A full-scale node (the ring's neighbours converge to V_high) converts to the top code.
  check(tb::reg_read(chip, rm::kId, "ID") == rm::kIdValue, "the chip still answers");
  // One chip per process, also after the first is gone. (Checked after destroying the first:
  // an exception thrown once SystemC's coroutines have run leaves AddressSanitizer's view of the
  // main stack stale, and the first chip's destructor would then be reported falsely;
  // google/sanitizers#189.)
  owner.reset();
  try {
    cosim::EmulatedChip second(make_config(o));
    check(false, "a second EmulatedChip is rejected");
  } catch (const InputError&) {
    check(false, "a second EmulatedChip: hfgrid::Error, not InputError");
  } catch (const Error& e) {
    check(std::string(e.what()).find("one emulated chip per process") != std::string::npos,
          std::string("a second EmulatedChip: ") + e.what());
  }
  return check.finish();
}

/// A program-settle-readout run traced into a VCD with analog node voltages.
int run_vcd(const Options& o) {
  Checker check;
  if (!check(!o.vcd.empty(), "--vcd FILE given")) return 1;
  cosim::CosimConfig cfg = make_config(o);
  const Index n = o.array;
  cfg.traced_nodes = {n + 1, 2 * n + 2, n * n / 2 + n / 2, n * n - 1};
  cfg.trace_every_cycles = 1;
  {
    cosim::EmulatedChip chip(cfg);
    tb::reg_write(chip, rm::kGateDac, 1, "GATE_DAC");  // the slowest array: a visible settle
    tb::reg_write(chip, rm::kIrqEnable, rm::irq::kSettled, "IRQ_ENABLE");
    chip.run_cycles(150);  // power-up: the array charges to V_high
    const Grid grid = scenario_map(o);
    Grid no_goals = grid;
    for (Index c = 0; c < grid.size(); ++c)
      if (no_goals[c] == CellKind::Goal) no_goals[c] = CellKind::Free;
    tb::program_changes(chip, Grid(GridShape({n, n})), no_goals);
    tb::program_changes(chip, no_goals, grid);  // the goals last: the settle transient starts here
    tb::settle(chip, 300);
    tb::single_conversion(chip, static_cast<std::uint32_t>(n + 1));
    const tb::BurstResult r = tb::burst_readout(chip);
    check(r.node.size() == static_cast<std::size_t>(n * n), "burst complete");
  }
  std::ifstream in(o.vcd);
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  for (const char* sig : {"$enddefinitions", "pclk", "psel", "prdata", "irq", "adc_sample", "sar_dac", "comp",
                          "clamp_lo", "v_x1_y1", "v_x2_y2", "v_held", "v_dac", "v_high", "v_gate"})
    check(s.find(sig) != std::string::npos, std::string("VCD has ") + sig);
  std::cout << "VCD " << o.vcd << ": " << s.size() << " bytes\n";
  return check.finish();
}

/// One host-driver scenario over the host bus of `o`, recorded into o.transcript_out.
int run_transcript(const Options& o) {
  if (o.transcript_out.empty()) throw InputError("--transcript-out FILE is required");
  cosim::EmulatedChip chip(make_config(o));
  const tb::BusTranscript t = tb::run_driver_scenario(chip, scenario_map(o));
  tb::write_transcript(o.transcript_out, t);
  std::cout << o.host_bus << ": " << t.transfers.size() << " transfers, " << t.codes.size() << " codes, "
            << chip.cycles() << " cycles\n";
  return 0;
}

/// The same host-driver scenario over APB and over TLM (each in its own process: one design per
/// process), compared transfer by transfer and code by code.
int run_tlm_vs_apb(const Options& o, const char* self) {
  Checker check;
  std::vector<tb::BusTranscript> runs;
  for (const char* bus : {"apb", "tlm"}) {
    const std::string out =
        (hfgrid::test::process_temp_dir() / (std::string("transcript_") + bus + ".txt")).string();
    std::vector<std::string> args = child_args(self, "transcript", o);
    args.insert(args.end(), {"--host-bus", bus, "--transcript-out", out});
    const auto wall0 = std::chrono::steady_clock::now();
    const hfgrid::ProcessResult run = hfgrid::run_process(args);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    std::cout << bus << " run: wall " << fmt(wall) << " s\n";
    if (!check(run.ok(), std::string("the run over ") + bus + " completes (" + run.describe() + ")"))
      return 1;
    runs.push_back(tb::read_transcript(out));
    std::remove(out.c_str());
  }
  tb::compare_transcripts(runs[0], runs[1], check);
  return check.finish();
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"hfgrid co-simulation testbench (rtl + analog core through the APB transport)"};
  app.add_option("--scenario", o.scenario)
      ->check(CLI::IsMember(
          {"scoreboard", "realistic", "modes", "bus", "vcd", "tlm", "tlm-platform", "transcript"}));
  // The built configurations, from the one list (rtl/built_chips.h).
  const std::vector<unsigned> arrays(std::begin(rtl::kBuiltArrays), std::end(rtl::kBuiltArrays));
  const std::vector<unsigned> bits(std::begin(rtl::kBuiltAdcBits), std::end(rtl::kBuiltAdcBits));
  app.add_option("--array", o.array)->check(CLI::IsMember(arrays));
  app.add_option("--adc-bits", o.bits)->check(CLI::IsMember(bits));
  app.add_option("--adcs", o.adcs, "SAR converters working in parallel (1..256, dividing the array)");
  app.add_option("--map", o.map, "MovingAI street map of array x array cells (scoreboard)");
  app.add_option("--mode", o.mode)->check(CLI::IsMember({"time", "cycle"}));
  app.add_option("--bc", o.bc)->check(CLI::IsMember({"dirichlet", "neumann"}));
  app.add_option("--model", o.model)->check(CLI::IsMember({"linear", "mosfet"}));
  app.add_option("--process", o.process)->check(CLI::IsMember({"2um", "65nm"}));
  app.add_option("--mismatch", o.mismatch, "Pelgrom mismatch seed")->check(CLI::NonNegativeNumber);
  app.add_option("--noise", o.noise, "kT/C noise seed")->check(CLI::NonNegativeNumber);
  app.add_flag("--finite-clamps", o.finite_clamps, "clamp through switches (r_switch) instead of ideally");
  app.add_option("--clamp-topology", o.clamp_topology,
                 "channels at a clamped cell end at its rail (rail) or its node (node)")
      ->check(CLI::IsMember({"rail", "node"}));
  app.add_option("--seed", o.seed, "map seed");
  app.add_option("--max-lsb", o.max_lsb, "realistic: bound on max |code - CHOLMOD code|")
      ->check(CLI::PositiveNumber);
  app.add_option("--gate-code", o.gate_code, "GATE_DAC code (default 255; 1 for the 16x16 scoreboard)")
      ->check(CLI::Range(1u, 255u));
  app.add_option("--vcd", o.vcd);
  app.add_option("--samples-out", o.samples_out);
  app.add_option("--host-bus", o.host_bus, "the host's path to the registers: the APB transport or TLM-2.0")
      ->check(CLI::IsMember({"apb", "tlm"}));
  app.add_option("--transcript-out", o.transcript_out, "transcript: the recorded transfers and codes");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  try {
    if (o.scenario == "scoreboard") return run_scoreboard(o, false);
    if (o.scenario == "realistic") return run_scoreboard(o, true);
    if (o.scenario == "modes") return run_modes(o, "/proc/self/exe");
    if (o.scenario == "bus") return run_bus(o);
    if (o.scenario == "transcript") return run_transcript(o);
    if (o.scenario == "tlm") return run_tlm_vs_apb(o, "/proc/self/exe");
    if (o.scenario == "tlm-platform") return tb::run_tlm_platform(make_config(o));
    return run_vcd(o);
  } catch (const InputError& e) {
    std::cerr << "tb_cosim: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "FAIL tb_cosim: " << e.what() << "\n";
    return 1;
  }
}
