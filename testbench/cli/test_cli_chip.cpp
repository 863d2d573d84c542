// End-to-end tests of the chip commands: `hfgrid cosim` and `hfgrid plan --backend chip`. Every
// chip run is its own process (one EmulatedChip per process).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.h"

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

}  // namespace
}  // namespace hfgrid::test
