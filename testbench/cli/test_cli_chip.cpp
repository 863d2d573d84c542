// End-to-end tests of the chip commands: `hfgrid cosim` and `hfgrid plan --backend chip`. Every
// chip run is its own process (one EmulatedChip per process).
#include <gtest/gtest.h>

#include <deque>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "hfgrid/core/grid_algorithms.h"
#include "hfgrid/core/map_io.h"
#include "hfgrid/core/npy.h"

namespace hfgrid::test {
namespace {

// A 24x16 MovingAI map: a wall at x = 11 over the full height but for a gap at y = 12.
std::string small_map() {
  const auto p = temp_dir() / "small.map";
  std::ofstream out(p);
  out << "type octile\nheight 16\nwidth 24\nmap\n";
  for (int y = 0; y < 16; ++y) {
    std::string row(24, '.');
    if (y != 12) row[11] = '@';
    out << row << "\n";
  }
  return p.string();
}

// A 14x12 map for the 16x16 chip: a wall at x = 6 but for a gap at y = 9.
std::string tiny_map() {
  const auto p = temp_dir() / "tiny.map";
  std::ofstream out(p);
  out << "type octile\nheight 12\nwidth 14\nmap\n";
  for (int y = 0; y < 12; ++y) {
    std::string row(14, '.');
    if (y != 9) row[6] = '@';
    out << row << "\n";
  }
  return p.string();
}

TEST(CliChip, CosimJsonHasTheKeysAndMatchesTheDigitalReference) {
  const auto r = run_cli("cosim --map " + small_map() + " --goal 20,8 --bc mixed --k 0.5 --array 16 --json");
  ASSERT_EQ(r.code, 2) << "the 24x16 map does not fit a 16x16 array and the driver does not tile:\n" << r.err;
  EXPECT_NE(r.err.find("does not tile"), std::string::npos) << r.err;
  const auto ok = run_cli("cosim --map " + tiny_map() +
                          " --goal 12,4 --bc mixed --k 0.5 --array 16 --adc-bits 10 --ideal-clamps --json");
  ASSERT_EQ(ok.code, 0) << ok.err;
  const auto j = nlohmann::json::parse(ok.out);
  for (const char* key : {"cycles", "sim_time_s", "settle_cycles", "max_lsb_error_vs_reference", "wall_s"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(j["cycles"].is_number_integer());
  EXPECT_TRUE(j["settle_cycles"].is_number_integer());
  EXPECT_GT(j["cycles"].get<long>(), j["settle_cycles"].get<long>());
  EXPECT_NEAR(j["sim_time_s"].get<double>(), j["cycles"].get<double>() / 100e6, 1e-6);
  // linear model, ideal clamps: the chip is the digital solution quantised, within an LSB
  EXPECT_LE(j["max_lsb_error_vs_reference"].get<double>(), 1.0) << ok.out;
  ASSERT_EQ(j["settles"].size(), 2u);
  // the driver's settle is never shorter than the emulator's own time to half an LSB
  for (const auto& s : j["settles"])
    EXPECT_GE(s["settle_s"].get<double>(), s["emulator_half_lsb_s"].get<double>());
}

TEST(CliChip, CosimBadInputExits2) {
  const std::string m = small_map();
  for (const std::string args :
       {"--goal 20,8 --array 32", "--goal 20,8 --adc-bits 9", "--goal 30,8", "--goal 20,8 --settle-cycles 0",
        "--goal 20,8 --mode sometimes", "--goal 20,8 --model bjt", "--goal 20,8 --process 7nm",
        "--goal 20,8 --bc given", "--goal 20,8 --k 0.5", "--goal 20,8 --clock-hz -5"}) {
    const auto r = run_cli("cosim --map " + m + " " + args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("error"), std::string::npos) << args << "\n" << r.err;
  }
  const auto big = run_cli("cosim --map " + source_path("../shared/data/maps/movingai/Berlin_1_256.map") +
                           " --goal 10,10");
  EXPECT_EQ(big.code, 2) << big.err;
  EXPECT_NE(big.err.find("--scale"), std::string::npos) << big.err;
}

// Parallel converters read the same settled array: the codes of K = 1, K = 8 and K = N (a whole
// row at once) agree exactly, each within an LSB of the CHOLMOD solution, and the read-out takes
// fewer cycles with more converters (FIFO_PACKED: two codes a bus read).
TEST(CliChip, ParallelConvertersReadTheSameCodesAsOne) {
  std::vector<std::string> files;
  std::vector<long> readout;
  for (const unsigned k : {1u, 8u, 64u}) {
    const auto codes = temp_dir() / ("codes_k" + std::to_string(k) + ".npy");
    const auto r = run_cli("cosim --map " + small_map() +
                           " --goal 20,8 --bc mixed --array 64 --ideal-clamps --settle-margin 2 --adcs " +
                           std::to_string(k) + " --codes " + codes.string() + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["adcs"].get<unsigned>(), k);
    EXPECT_LE(j["max_lsb_error_vs_reference"].get<double>(), 1.0) << r.out;
    ASSERT_EQ(j["settles"].size(), 2u);
    readout.push_back(j["settles"][0]["readout_cycles"].get<long>());
    files.push_back(slurp(codes));
    ASSERT_GT(files.back().size(), 2u * 24 * 16 * 8) << "two 24x16 planes of float64";
  }
  EXPECT_EQ(files[0], files[1]) << "K = 8 read other codes than K = 1";
  EXPECT_EQ(files[0], files[2]) << "K = 64 read other codes than K = 1";
  // 384 nodes: one converter needs 15 cycles a node; 8 and 64 are limited by the bus (2 codes a
  // transfer of at least 2 cycles)
  EXPECT_GE(readout[0], 384 * 15);
  EXPECT_LT(readout[1] * 3, readout[0]) << readout[1] << " vs " << readout[0];
  EXPECT_LE(readout[2], readout[1]);
  EXPECT_GE(readout[2], 384);
}

// --host-bus tlm: the driver reaches the registers through the chip's TLM-2.0 target socket, each
// transaction one APB transfer, so the codes, the cycle counts and the settles are the APB run's
// exactly (docs/cosim.md, "TLM-2.0 target socket").
TEST(CliChip, TlmHostBusReadsWhatApbReads) {
  std::vector<std::string> codes;
  std::vector<nlohmann::json> runs;
  for (const char* bus : {"apb", "tlm"}) {
    const auto file = temp_dir() / (std::string("codes_") + bus + ".npy");
    const auto r =
        run_cli("cosim --map " + small_map() + " --goal 20,8 --bc dirichlet --array 64 --adcs 8 --host-bus " +
                bus + " --codes " + file.string() + " --json");
    ASSERT_EQ(r.code, 0) << bus << ": " << r.err;
    runs.push_back(nlohmann::json::parse(r.out));
    codes.push_back(slurp(file));
  }
  EXPECT_EQ(codes[0], codes[1]) << "the TLM run read other codes";
  ASSERT_EQ(runs[0]["settles"].size(), runs[1]["settles"].size());
  for (std::size_t i = 0; i < runs[0]["settles"].size(); ++i)
    EXPECT_EQ(runs[0]["settles"][i], runs[1]["settles"][i]) << i;
  EXPECT_EQ(runs[0]["max_lsb_error_vs_reference"], runs[1]["max_lsb_error_vs_reference"]);
  const auto bad = run_cli("cosim --map " + small_map() + " --goal 20,8 --array 64 --host-bus pci");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--host-bus"), std::string::npos) << bad.err;
}

TEST(CliChip, BadConverterCountsExit2NamingTheOption) {
  for (const std::string k : {"0", "3", "300", "128"}) {
    const auto r = run_cli("cosim --map " + small_map() + " --goal 20,8 --array 64 --adcs " + k);
    EXPECT_EQ(r.code, 2) << k << "\n" << r.err;
    EXPECT_NE(r.err.find("--adcs"), std::string::npos) << k << "\n" << r.err;
  }
  const auto p = run_cli("plan --map " + small_map() + " --start 2,2 --goal 20,2 --adcs 4");
  EXPECT_EQ(p.code, 2) << p.err;
  EXPECT_NE(p.err.find("--backend chip"), std::string::npos) << p.err;
}

// The clamp topology (docs/analog-model.md): the node topology with finite switches reports
// design_rule_ok false and warns; the rail topology reports true, does not warn, and with the
// same finite switches reads the ideal reference within an LSB (its free cells see the
// ideal-clamp network), where the node topology's leaky goal is hundreds of LSB off.
TEST(CliChip, ClampTopologyDesignRule) {
  const std::string base = "cosim --map " + tiny_map() + " --goal 12,4 --array 16 --adc-bits 10 --json";
  const auto node = run_cli(base + " --clamp-topology node");
  ASSERT_EQ(node.code, 0) << node.err;
  const auto jn = nlohmann::json::parse(node.out);
  EXPECT_EQ(jn["clamp_topology"], "node");
  EXPECT_FALSE(jn["design_rule_ok"].get<bool>());
  EXPECT_NE(node.err.find("warning: --clamp-topology node"), std::string::npos) << node.err;
  EXPECT_GT(jn["max_lsb_error_vs_reference"].get<double>(), 10.0);
  const auto rail = run_cli(base);  // the default
  ASSERT_EQ(rail.code, 0) << rail.err;
  const auto jr = nlohmann::json::parse(rail.out);
  EXPECT_EQ(jr["clamp_topology"], "rail");
  EXPECT_TRUE(jr["design_rule_ok"].get<bool>());
  EXPECT_EQ(rail.err.find("warning: --clamp-topology"), std::string::npos) << rail.err;
  EXPECT_LE(jr["max_lsb_error_vs_reference"].get<double>(), 1.0) << rail.out;
  const auto bad = run_cli(base + " --clamp-topology wire");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--clamp-topology"), std::string::npos) << bad.err;
}

TEST(CliChip, PlanThroughTheChipReachesTheGoal) {
  const auto r = run_cli("plan --map " + tiny_map() +
                         " --start 2,2 --goal 12,2 --bc neumann --backend chip --array 16 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["reached"].get<bool>());
  EXPECT_TRUE(j["field_guided"].get<bool>());
  EXPECT_EQ(j["backend"], "chip");
  // the wall is at x = 6 with its gap at y = 9: the path must pass through the gap
  bool through_gap = false;
  for (const auto& p : j["path"])
    through_gap |= std::abs(p[0].get<double>() - 6.0) < 0.5 && std::abs(p[1].get<double>() - 9.0) < 0.5;
  EXPECT_TRUE(through_gap);
}

TEST(CliChip, PlanWithTheDescentUnit) {
  const auto r =
      run_cli("plan --map " + tiny_map() +
              " --start 2,2 --goal 12,2 --bc neumann --backend chip --chip-path descent --array 16 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["reached"].get<bool>()) << j["reason"];
  EXPECT_EQ(j["chip_path"], "descent");
  const auto& path = j["path"];
  ASSERT_GE(path.size(), 2u);
  // descent-unit paths step between face neighbours
  for (std::size_t i = 1; i < path.size(); ++i)
    EXPECT_EQ(std::abs(path[i][0].get<double>() - path[i - 1][0].get<double>()) +
                  std::abs(path[i][1].get<double>() - path[i - 1][1].get<double>()),
              1.0);
  EXPECT_EQ(path.back()[0].get<double>(), 12.0);
  EXPECT_EQ(path.back()[1].get<double>(), 2.0);
  // it passes the wall through its gap
  bool through_gap = false;
  for (const auto& p : path) through_gap |= p[0].get<double>() == 6.0 && p[1].get<double>() == 9.0;
  EXPECT_TRUE(through_gap);
}

TEST(CliChip, PlanChipOptionsNeedTheChipBackend) {
  const auto r = run_cli("plan --map " + small_map() + " --start 2,2 --goal 20,2 --array 16");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--backend chip"), std::string::npos) << r.err;
  const auto d = run_cli("plan --map " + small_map() +
                         " --start 2,2 --goal 20,2 --bc mixed --backend chip --chip-path descent");
  EXPECT_EQ(d.code, 2) << d.err;
  const auto f = run_cli("plan --map " + small_map() + " --start 2,2 --goal 20,2 --backend analog");
  EXPECT_EQ(f.code, 2) << f.err;
}

TEST(CliChip, CosimWritesAVcd) {
  const auto vcd = temp_dir() / "run.vcd";
  const auto r = run_cli("cosim --map " + tiny_map() +
                         " --goal 12,4 --array 16 --adc-bits 8 --trace 11,4 --vcd " + vcd.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string text = slurp(vcd);
  EXPECT_NE(text.find("$enddefinitions"), std::string::npos);
  EXPECT_NE(text.find("paddr"), std::string::npos);     // the APB bus
  EXPECT_NE(text.find("v_x11_y4"), std::string::npos);  // the traced analog node
}

// Successive goal expansion (docs/chip-driver.md, "A complete field through the chip"): on the
// four street maps at 64 x 64, with kT/C noise, mismatch and the MOSFET model at 8 and 10 bits,
// every cell the test's own breadth-first search reaches from the goal is resolved, and every
// path read from --complete-out steps between 4-neighbours free in the map, never to a later
// round, and ends at the goal.
TEST(CliChip, CompleteFieldThroughTheChipOnStreetMaps) {
  struct Case {
    const char* map;
    const char* options;
  };
  const Case cases[] = {
      {"Berlin_1_256", "--adc-bits 8 --model mosfet --mismatch-seed 3 --noise-seed 5"},
      {"Boston_2_256", "--adc-bits 10 --process 65nm --mismatch-seed 1 --noise-seed 2"},
      {"Denver_2_256", "--adc-bits 12 --noise-seed 7 --adcs 16"},
      {"Milan_2_256",
       "--adc-bits 8 --model mosfet --process 65nm --mismatch-seed 4 --noise-seed 9 --adcs 8"}};
  for (const Case& k : cases) {
    const std::string path = source_path(std::string("../shared/data/maps/movingai/") + k.map + ".map");
    const Grid map = downscale_any_blocked(read_movingai_map(path), 4);
    const Index w = map.shape().extent(0), n = map.size();
    // the goal: the free cell nearest the centre
    Index goal = -1, best = 0;
    for (Index c = 0; c < n; ++c) {
      const Index d = std::abs(c % w - w / 2) + std::abs(c / w - w / 2);
      if (!is_blocked(map[c]) && (goal < 0 || d < best)) goal = c, best = d;
    }
    ASSERT_GE(goal, 0);
    std::vector<char> reach(static_cast<std::size_t>(n), 0);
    std::deque<Index> queue{goal};
    reach[static_cast<std::size_t>(goal)] = 1;
    Index reachable = 0;
    while (!queue.empty()) {
      const Index c = queue.front();
      queue.pop_front();
      const Index x = c % w, y = c / w;
      for (const Index nb : {x > 0 ? c - 1 : -1, x + 1 < w ? c + 1 : -1, y > 0 ? c - w : -1,
                             y + 1 < map.shape().extent(1) ? c + w : -1})
        if (nb >= 0 && !is_blocked(map[nb]) && !reach[static_cast<std::size_t>(nb)]) {
          reach[static_cast<std::size_t>(nb)] = 1, ++reachable;
          queue.push_back(nb);
        }
    }
    const std::string out = (temp_dir() / (std::string(k.map) + "_complete.npy")).string();
    const std::string what = std::string(k.map) + " " + k.options;
    const auto r = run_cli("cosim --map " + path + " --scale 4 --array 64 --goal " +
                           std::to_string(4 * (goal % w)) + "," + std::to_string(4 * (goal / w)) +
                           " --complete --complete-out " + out + " --json " + k.options);
    ASSERT_EQ(r.code, 0) << what << "\n" << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_DOUBLE_EQ(j["validity_percent"].get<double>(), 100.0) << what;
    EXPECT_EQ(j["complete"]["reachable"].get<Index>(), reachable) << what;
    EXPECT_EQ(j["rounds"], j["settle_count"]) << what;
    EXPECT_GE(j["rounds"].get<int>(), 2) << what;
    EXPECT_GT(j["chip_time_s"].get<double>(), 0.0) << what;
    std::vector<Index> extents;
    const std::vector<double> planes = read_npy_field(out, &extents);
    ASSERT_EQ(planes.size(), static_cast<std::size_t>(2 * n)) << what;
    const auto round = [&](Index c) { return static_cast<int>(planes[static_cast<std::size_t>(c)]); };
    const auto next = [&](Index c) { return static_cast<Index>(planes[static_cast<std::size_t>(n + c)]); };
    for (Index c = 0; c < n; ++c) {
      if (!reach[static_cast<std::size_t>(c)]) {
        EXPECT_EQ(round(c), -1) << what << " cell " << c;
        continue;
      }
      if (c == goal) {
        EXPECT_EQ(round(c), 0) << what;
        continue;
      }
      ASSERT_GE(round(c), 1) << what << " cell " << c << " not resolved";
      Index cur = c, steps = 0;
      while (cur != goal && steps <= n) {
        const Index nx = next(cur);
        ASSERT_GE(nx, 0) << what << " the path of " << c << " stops at " << cur;
        const Index dx = std::abs(nx % w - cur % w), dy = std::abs(nx / w - cur / w);
        ASSERT_EQ(dx + dy, 1) << what << ": " << cur << " -> " << nx << " is not a 4-neighbour step";
        ASSERT_FALSE(is_blocked(map[nx])) << what << ": the path of " << c << " enters an obstacle";
        ASSERT_LE(round(nx), round(cur)) << what << ": a step to a later round";
        cur = nx;
        ++steps;
      }
      ASSERT_EQ(cur, goal) << what << ": the path of " << c << " does not end at the goal";
    }
  }
}

// --complete needs Dirichlet obstacles: Neumann and mixed are refused with the reason; the output
// file needs --complete.
TEST(CliChip, CompleteRefusesNeumannAndMixed) {
  for (const char* bc : {"neumann", "mixed"}) {
    const auto r = run_cli("cosim --map " + tiny_map() + " --goal 12,4 --array 16 --complete --bc " + bc);
    EXPECT_EQ(r.code, 2) << bc;
    EXPECT_NE(r.err.find("--complete: needs --bc dirichlet"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("flat"), std::string::npos) << r.err;
  }
  const auto o = run_cli("cosim --map " + tiny_map() + " --goal 12,4 --array 16 --complete-out x.npy");
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("--complete-out: needs --complete"), std::string::npos) << o.err;
}

// plan --backend chip --complete: every path is the chip's descent across the rounds (each
// round's snapshot, or the descent unit round by round), checked here step by step on the
// downscaled map (4-neighbour steps, free cells, the goal last); no plateau search, no digital
// field, every step from the chip. And a scenario sample through --scen.
TEST(CliChip, PlanCompleteFollowsTheChipAcrossRounds) {
  const std::string path = source_path("../shared/data/maps/movingai/Milan_2_256.map");
  const Grid coarse = downscale_any_blocked(read_movingai_map(path), 4);
  const Index w = coarse.shape().extent(0);
  std::vector<Index> free_cells;
  for (Index c = 0; c < coarse.size(); ++c)
    if (!is_blocked(coarse[c])) free_cells.push_back(c);
  ASSERT_GT(free_cells.size(), 100u);
  const Index goal = free_cells[free_cells.size() / 2];
  const auto starts_file = temp_dir() / "complete_starts.txt";
  {
    std::ofstream o(starts_file);
    for (std::size_t i = 0; i < free_cells.size(); i += free_cells.size() / 25)
      o << 4 * (free_cells[i] % w) << "," << 4 * (free_cells[i] / w) << "\n";
  }
  for (const char* mode : {"streamline", "descent"}) {
    const auto r = run_cli("plan --backend chip --complete --map " + path + " --scale 4 --goal " +
                           std::to_string(4 * (goal % w)) + "," + std::to_string(4 * (goal / w)) +
                           " --starts " + starts_file.string() + " --chip-path " + mode +
                           " --adcs 16 --adc-bits 10 --noise-seed 3 --mismatch-seed 2 --json");
    ASSERT_EQ(r.code, 0) << mode << "\n" << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_DOUBLE_EQ(j["complete"]["validity_percent"].get<double>(), 100.0) << mode;
    Index unit = 0;
    for (const auto& q : j["queries"]) {
      if (!q["reachable"].get<bool>()) continue;
      ASSERT_TRUE(q["reached"].get<bool>()) << mode << " " << q["reason"];
      EXPECT_EQ(q["escapes"], 0) << mode;
      EXPECT_EQ(q["chip_steps"], q["steps"]) << mode;
      const auto& pts = q["path"];
      ASSERT_FALSE(pts.empty());
      EXPECT_EQ(static_cast<Index>(pts.size()) - 1, q["chip_steps"].get<Index>()) << mode;
      for (std::size_t i = 0; i < pts.size(); ++i) {
        const Index x = std::lround(pts[i][0].get<double>()), y = std::lround(pts[i][1].get<double>());
        ASSERT_FALSE(is_blocked(coarse[x + w * y])) << mode << ": the path enters an obstacle at " << pts[i];
        if (i > 0) {
          const Index px = std::lround(pts[i - 1][0].get<double>()),
                      py = std::lround(pts[i - 1][1].get<double>());
          ASSERT_EQ(std::abs(x - px) + std::abs(y - py), 1)
              << mode << ": not a 4-neighbour step at " << pts[i];
        }
      }
      EXPECT_EQ(std::lround(pts.back()[0].get<double>()) + w * std::lround(pts.back()[1].get<double>()),
                goal);
      unit += q["unit_steps"].get<Index>();
    }
    if (std::string(mode) == "descent")
      EXPECT_GT(unit, 0) << "the descent unit chose steps";
    else
      EXPECT_EQ(unit, 0);
  }
  const auto sc = run_cli("plan --backend chip --complete --adcs 16 --map " + path + " --scale 4 --scen " +
                          path + ".scen --sample 12 --json");
  ASSERT_EQ(sc.code, 0) << sc.err;
  const auto js = nlohmann::json::parse(sc.out);
  EXPECT_GT(js["queries"].get<Index>(), 0);
  EXPECT_EQ(js["field_guided"], js["queries"]);
  EXPECT_EQ(js["escapes"], 0);
  const auto bad =
      run_cli("plan --backend chip --complete --bc neumann --map " + path + " --scale 4 --goal " +
              std::to_string(4 * (goal % w)) + "," + std::to_string(4 * (goal / w)) + " --start 0,0");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--complete: needs --bc dirichlet"), std::string::npos) << bad.err;
  const auto dig = run_cli("plan --complete --map " + path + " --goal 0,0 --start 4,4");
  EXPECT_EQ(dig.code, 2);
  EXPECT_NE(dig.err.find("--complete"), std::string::npos) << dig.err;
}

}  // namespace
}  // namespace hfgrid::test
