// Sweep configs: expansion, every kind of bad config, map scaling and goal placement against
// closed-form and brute-force references, the CSV's resume primitives, exponent fits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

#include "expect_error.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/map_generator.h"
#include "hfgrid/sweep/sweep_config.h"
#include "hfgrid/sweep/sweep_csv.h"
#include "hfgrid/sweep/sweep_plots.h"
#include "private_temp.h"

namespace hfgrid::sweep {
namespace {

SweepConfig parse(const std::string& text) { return parse_sweep_config(text, "cfg.json", "."); }

/// Expects an InputError whose message contains every fragment.
void expect_error(const std::string& text, const std::vector<std::string>& fragments) {
  SCOPED_TRACE(text);
  test::expect_input_error([&] { parse(text); }, fragments, "cfg.json");  // names the file first
}

TEST(SweepConfig, ExpandsTheCartesianProductWithoutDuplicates) {
  const auto cfg =
      parse(R"({"sweep": {"n": [8, 16], "boundary": ["dirichlet", {"type": "mixed", "k": [0.25, 0.5]}],
    "map": [{"family": "random", "density": 0.1, "seed": [1, 2]}, "empty"], "adc_bits": [8, 10],
    "a_vt_volt_um": [0, 0.003], "mismatch_seed": [1, 2, 3]}})");
  // a_vt = 0 makes the mismatch seed irrelevant: 1 + 3 mismatch points, not 2 x 3.
  EXPECT_EQ(cfg.runs.size(), 2u * 3u * 3u * 2u * 4u);
  std::set<std::string> keys;
  for (const auto& r : cfg.runs) keys.insert(run_key(r, cfg.settings));
  EXPECT_EQ(keys.size(), cfg.runs.size());
  // Presets resolved: 2um by default.
  EXPECT_DOUBLE_EQ(cfg.runs[0].v_gate_volt, 5.0);
  EXPECT_DOUBLE_EQ(cfg.runs[0].c_node_farad, 50e-15);
}

TEST(SweepConfig, RunKeysStayTheKeysOfStoredCsvs) {
  // A CSV resumes by run key, so a run's canonical text and its hash must never change. The keys
  // here were computed from the text by an independent FNV-1a 64 (offset 0xcbf29ce484222325,
  // prime 0x100000001b3, over the text's bytes) outside hfgrid.
  // Node-topology runs keep the keys they had before the topology was part of a run.
  const auto cfg = parse(R"({"sweep": {"n": [8], "clamp_topology": ["node"]}})");
  const std::string text =
      "n=8;bc=dirichlet;map=empty;goal=center;process=2um;model=linear;v_gate=5;c_node=5.0000000000000002e-"
      "14;"
      "bits=10;a_vt=0;leakage=0;t_max=0.01;noise=1;ideal_clamps=0;solver=0";
  EXPECT_EQ(canonical_text(cfg.runs.at(0), cfg.settings), text);
  EXPECT_EQ(run_key(cfg.runs.at(0), cfg.settings), "abf06d0e67321e45");
  EXPECT_EQ(group_key(cfg.runs.at(0), cfg.settings), "97edf8f7b3484b9d");
  // The rail topology, the default, adds clamp=rail (as the setting did before it was a dimension).
  const auto rail = parse(R"({"sweep": {"n": [8]}})");
  std::string rail_text = text;
  rail_text.insert(rail_text.find(";solver="), ";clamp=rail");
  EXPECT_EQ(canonical_text(rail.runs.at(0), rail.settings), rail_text);
  EXPECT_EQ(run_key(rail.runs.at(0), rail.settings), "131e6526f5e33a50");
  EXPECT_EQ(group_key(rail.runs.at(0), rail.settings), "2268ce612eeb0a38");
}

// The clamp topology is a dimension (docs/sweeps.md): rail by default, both on request, each its
// own run with its own key and CSV value; the old setting is refused with where it went.
TEST(SweepConfig, ClampTopologyIsADimension) {
  const auto one = parse(R"({"sweep": {"n": [8]}})");
  ASSERT_EQ(one.runs.size(), 1u);
  EXPECT_EQ(one.runs[0].clamp_topology, emulator::ClampTopology::Rail);
  EXPECT_EQ(emulator_params(one.runs[0], one.settings).clamp_topology, emulator::ClampTopology::Rail);
  const auto both = parse(R"({"sweep": {"n": [8], "clamp_topology": ["rail", "node"]}})");
  ASSERT_EQ(both.runs.size(), 2u);
  EXPECT_EQ(both.runs[1].clamp_topology, emulator::ClampTopology::Node);
  EXPECT_EQ(emulator_params(both.runs[1], both.settings).clamp_topology, emulator::ClampTopology::Node);
  EXPECT_NE(run_key(both.runs[0], both.settings), run_key(both.runs[1], both.settings));
  const auto& cols = csv_columns();
  const auto at =
      static_cast<std::size_t>(std::find(cols.begin(), cols.end(), "clamp_topology") - cols.begin());
  ASSERT_LT(at, cols.size());
  EXPECT_EQ(csv_row(both.runs[0], both.settings, RunResult{})[at], "rail");
  EXPECT_EQ(csv_row(both.runs[1], both.settings, RunResult{})[at], "node");
  expect_error(R"({"sweep": {"n": [8], "clamp_topology": ["wire"]}})", {"sweep.clamp_topology[0]"});
  expect_error(R"({"sweep": {"n": [8]}, "settings": {"clamp_topology": "rail"}})",
               {"settings.clamp_topology", "sweep dimension"});
}

TEST(SweepConfig, RunKeyDependsOnEveryParameter) {
  const auto a = parse(R"({"sweep": {"n": [8]}})").runs.at(0);
  const SweepSettings s;
  auto b = a;
  b.adc_bits = 11;
  EXPECT_NE(run_key(a, s), run_key(b, s));
  b = a;
  b.map.seed = 3;  // empty map: the seed is not a parameter
  EXPECT_EQ(run_key(a, s), run_key(b, s));
  SweepSettings s2;
  s2.noise_seed = 2;
  EXPECT_NE(run_key(a, s), run_key(a, s2));
  EXPECT_EQ(group_key(a, s), group_key(
                                 [&] {
                                   auto c = a;
                                   c.n = 64;
                                   return c;
                                 }(),
                                 s));
}

TEST(SweepConfig, BadConfigsNameTheKeyAndPath) {
  expect_error(R"({"sweep": {"n": [8]}, "setings": {}})", {"setings", "unknown key"});
  expect_error(R"({"sweep": {"n": [8], "bits": [8]}})", {"sweep.bits", "unknown key"});
  expect_error(R"({"sweep": {"n": [8], "map": [{"family": "random", "densty": 0.1}]}})",
               {"sweep.map[0].densty"});
  expect_error(R"({"sweep": {"n": [8]}, "settings": {"t_max": 1}})", {"settings.t_max"});
  expect_error(R"({"sweep": {"n": [8], "adc_bits": []}})", {"sweep.adc_bits", "empty"});
  expect_error(R"({"sweep": {"n": []}})", {"sweep.n", "empty"});
  expect_error(R"({"sweep": {"n": [8, "16"]}})", {"sweep.n[1]", "integer"});
  expect_error(R"({"sweep": {"n": 8}})", {"sweep.n", "list"});
  expect_error(R"({"sweep": {"n": [2]}})", {"sweep.n[0]", "out of range [3, 1024]"});
  expect_error(R"({"sweep": {"n": [2048]}})", {"sweep.n[0]", "out of range"});
  expect_error(R"({"sweep": {"n": [8], "adc_bits": [16]}})", {"sweep.adc_bits[0]", "[6, 14]"});
  expect_error(R"({"sweep": {"n": [8], "adc_bits": [10.5]}})", {"sweep.adc_bits[0]", "integer"});
  expect_error(R"({"sweep": {"n": [16, 8], "map": [{"family": "maze", "corridor_width": 4}]}})",
               {"sweep.map[0]", "too wide for n = 8"});
  expect_error(R"({"sweep": {"n": [8], "map": [{"family": "random", "density": 1.0}]}})",
               {"sweep.map[0].density"});
  expect_error(R"({"sweep": {"n": [8], "map": [{"family": "random", "density": 0.9999999999, "seed": 1}]}})",
               {"sweep.map[0]", "no free cell"});
  expect_error(R"({"sweep": {"n": [8], "map": [{"family": "forest"}]}})", {"sweep.map[0].family", "forest"});
  expect_error(R"({"sweep": {"n": [8], "map": [{"family": "street", "file": "nowhere.map"}]}})",
               {"sweep.map[0].file", "no such map file"});
  // A name the file system refuses (longer than NAME_MAX; the fuzzer's find: the lookup threw
  // std::filesystem::filesystem_error out of the parser) is bad input like a missing file.
  expect_error(R"({"sweep": {"n": [8], "map": [{"family": "street", "file": ")" + std::string(300, 'b') +
                   R"(.map"}]}})",
               {"sweep.map[0].file", "cannot look up the map file", "File name too long"});
  expect_error(R"({"sweep": {"n": [8], "process": ["3nm"]}})", {"sweep.process[0]"});
  expect_error(R"({"sweep": {"n": [8], "boundary": ["mixed"]}})", {"sweep.boundary[0]", "k"});
  expect_error(R"({"sweep": {"n": [8], "boundary": [{"type": "mixed", "k": 1.5}]}})",
               {"sweep.boundary[0].k"});
  expect_error(R"({"sweep": {"n": [8], "v_gate_volt": [0.5]}})", {"sweep", "v_gate"});  // below VTO
  expect_error(R"({"sweep": {"n": [8], "c_node_farad": [-1e-15]}})", {"sweep.c_node_farad[0]"});
  expect_error(R"({"sweep": {"n": [8], "leakage": ["yes"]}})", {"sweep.leakage[0]", "true or false"});
  expect_error(R"({"sweep": {"n": [8], "mismatch_seed": [-1]}})", {"sweep.mismatch_seed[0]"});
  expect_error(R"({"settings": {}})", {"sweep", "missing"});
  expect_error("{\"sweep\": {\n\"n\": [8,]\n}}", {"cfg.json:2:", "not valid JSON"});
  expect_error(
      R"({"sweep": {"n": [16, 32, 64, 128, 256, 512, 1024, 3, 4, 5], "adc_bits": [6, 7, 8, 9, 10, 11, 12],
    "mismatch_seed": [1,2,3,4,5,6,7,8,9,10], "a_vt_volt_um": [0.001, 0.002, 0.003, 0.004, 0.005, 0.006, 0.007, 0.008, 0.009, 0.01],
    "leakage": [true, false], "model": ["linear", "mosfet"], "process": ["2um", "65nm"],
    "c_node_farad": ["preset", 1e-15]}})",
      {"sweep", "limit"});
}

TEST(SweepConfig, NumbersOutsideTheRangeOfADoubleNameTheKey) {
  // nlohmann's parser refuses them (out_of_range 406) before any key is read: the path is the
  // one the parser was at.
  expect_error(R"({"sweep": {"n": [8]}, "settings": {"t_max_s": 1e400}})",
               {"cfg.json: settings.t_max_s: ", "1e400", "outside the range of a double"});
  expect_error(R"({"sweep": {"n": [8], "v_gate_volt": [1.0, -1e400]}})", {"sweep.v_gate_volt[1]", "-1e400"});
  // A key given twice: RFC 8259 leaves it undefined and nlohmann keeps the last silently.
  expect_error(R"({"sweep": {"n": [8], "adc_bits": [8], "n": [64]}})",
               {"cfg.json: sweep.n: duplicate key 'n'"});
  expect_error(R"({"sweep": {"n": [8], "map": [{"family": "random", "density": 0.1, "density": 0.3}]}})",
               {"cfg.json: sweep.map[0].density: duplicate key 'density'"});
  // The same key in two objects is fine.
  EXPECT_NO_THROW(parse_sweep_config(R"({"sweep": {"n": [8], "map": [{"family": "random", "density": 0.1},
      {"family": "random", "density": 0.2}]}})",
                                     "cfg.json", "."));
  expect_error(R"({"sweep": {"n": [8], "map": [{"family": "random", "density": [0.1, 2e308]}]}})",
               {"sweep.map[0].density[1]", "2e308"});
  expect_error(R"({"sweep": {"n": [8]}, "plots": [{"kind": "settling_vs_n", "file": "a.png",
               "where": {"n": [8, {"x": [1e999]}]}}]})",
               {"plots[0].where.n[1].x[0]", "1e999"});
  expect_error("1e400", {"(top level)", "1e400"});
}

TEST(SweepConfig, StreetMapNamesMustBePrintableText) {
  // The file's name becomes the map label, which plots print in their keys and data files.
  expect_error("{\"sweep\": {\"n\": [8], \"map\": [{\"family\": \"street\", \"file\": \"a\\nb.map\"}]}}",
               {"cfg.json: sweep.map[0].file: ", "control character"});
  expect_error(
      "{\"sweep\": {\"n\": [8], \"map\": [{\"family\": \"street\", \"file\": [\"x.map\", \"\xff.map\"]}]}}",
      {"cfg.json:1: sweep.map[0].file[1]: not valid JSON", "ill-formed UTF-8"});
}

TEST(SweepConfig, StreetMapResolvedAgainstTheConfigFolder) {
  const test::PrivateTempDir tmp("hfgrid_sweep_cfg");
  const auto dir = tmp.path();
  std::filesystem::create_directories(dir / "maps");
  {
    std::ofstream m(dir / "maps" / "tiny.map");
    m << "type octile\nheight 4\nwidth 4\nmap\n....\n.@@.\n.@@.\n....\n";
    std::ofstream c(dir / "c.json");
    c << R"({"sweep": {"n": [8], "map": [{"family": "street", "file": "maps/tiny.map"}]}})";
  }
  const auto cfg = load_sweep_config((dir / "c.json").string());
  ASSERT_EQ(cfg.runs.size(), 1u);
  EXPECT_EQ(cfg.runs[0].map.file_label, "tiny.map");
  const Grid g = build_map(cfg.runs[0].map, 8);
  // Scaled 2x: the 2 x 2 block becomes the 4 x 4 block in the middle.
  for (Index y = 0; y < 8; ++y)
    for (Index x = 0; x < 8; ++x)
      EXPECT_EQ(g[x + 8 * y] != CellKind::Free, x >= 2 && x < 6 && y >= 2 && y < 6) << x << "," << y;
  std::filesystem::remove_all(dir);
}

TEST(SweepConfig, ScaleMapByIntegerFactorsAgainstClosedForm) {
  const Grid src = generate_random({12, 12}, 0.4, 7);
  // Down by 2: each target cell is a 2 x 2 block, blocked when >= 2 of its 4 cells are.
  const Grid down = scale_map(src, 6);
  for (Index y = 0; y < 6; ++y)
    for (Index x = 0; x < 6; ++x) {
      int b = 0;
      for (Index dy = 0; dy < 2; ++dy)
        for (Index dx = 0; dx < 2; ++dx) b += src[(2 * x + dx) + 12 * (2 * y + dy)] != CellKind::Free;
      EXPECT_EQ(down[x + 6 * y] != CellKind::Free, b >= 2);
    }
  // Up by 3: each target cell lies inside one source cell.
  const Grid up = scale_map(src, 36);
  for (Index y = 0; y < 36; ++y)
    for (Index x = 0; x < 36; ++x) EXPECT_EQ(up[x + 36 * y], src[x / 3 + 12 * (y / 3)]);
  // Same size: unchanged.
  EXPECT_EQ(scale_map(src, 12).cells(), src.cells());
}

TEST(SweepConfig, ClosedMazeHasItsSourceAtTheCorridorsFarEnd) {
  for (Index n : {13, 14, 17, 20}) {
    MapSpec m;
    m.family = MapFamily::Maze;
    m.corridor_width = 2;
    m.closed = true;
    const Grid g = build_map(m, n);
    ASSERT_EQ(g.count(CellKind::Source), 1) << n;
    for (Index i = 0; i < n; ++i)
      for (Index c : {i, i * n, (n - 1) + i * n, i + n * (n - 1)}) EXPECT_TRUE(is_blocked(g[c])) << n;
    // Brute-force BFS distances from (1, 1): the Source touches the farthest free cell.
    std::vector<Index> dist(static_cast<std::size_t>(g.size()), -1);
    std::vector<Index> q = {1 + n};
    dist[static_cast<std::size_t>(1 + n)] = 0;
    Index far = 0, src = -1;
    for (std::size_t h = 0; h < q.size(); ++h)
      for (int a = 0; a < 2; ++a)
        for (int d : {-1, 1}) {
          const Index nb = g.shape().neighbor(q[h], a, d);
          if (nb < 0) continue;
          if (g[nb] == CellKind::Source) src = q[h];
          if (g[nb] != CellKind::Free || dist[static_cast<std::size_t>(nb)] >= 0) continue;
          dist[static_cast<std::size_t>(nb)] = dist[static_cast<std::size_t>(q[h])] + 1;
          far = std::max(far, dist[static_cast<std::size_t>(nb)]);
          q.push_back(nb);
        }
    ASSERT_GE(src, 0) << n;
    EXPECT_GE(dist[static_cast<std::size_t>(src)], far - 2) << n;  // within the last room's width
  }
}

TEST(SweepConfig, GoalInTheLargestComponentNearestTheCentre) {
  // A wall splits a 9 x 9 map into a 3-column strip (left) and a 5-column part (right).
  Grid g(GridShape({9, 9}));
  for (Index y = 0; y < 9; ++y) g[3 + 9 * y] = CellKind::DirichletObstacle;
  const Index c = choose_goal(g, GoalPlacement::Center);
  // Brute force: the right part holds x = 4..8; nearest to (4, 4) is (4, 4) itself.
  EXPECT_EQ(c, 4 + 9 * 4);
  g[4 + 9 * 4] = CellKind::DirichletObstacle;
  const Index c2 = choose_goal(g, GoalPlacement::Center);
  EXPECT_EQ(c2, 4 + 9 * 3);                             // (4,3), (5,4), (4,5) tie: the lowest index wins
  EXPECT_EQ(choose_goal(g, GoalPlacement::Corner), 4);  // (4, 0): the right part's cell nearest (0, 0)
  EXPECT_EQ(choose_goal(g, GoalPlacement::None), -1);
}

TEST(SweepConfig, CosimRunsNeedAChipThatIsBuilt) {
  // The built rtl arrays (16, 64, 100, 128, 256) and ADC widths (8, 10, 12), the preset's gate voltage, node
  // capacitance and A_VT, no leakage model.
  expect_error(R"({"sweep": {"n": [16, 32], "adc": ["ideal", "cosim"]}})", {"sweep.adc", "n = 32"});
  expect_error(R"({"sweep": {"n": [16], "adc_bits": [14], "adc": ["cosim"]}})", {"sweep.adc", "not 14"});
  expect_error(R"({"sweep": {"n": [16], "v_gate_volt": [4.0], "adc": ["cosim"]}})",
               {"sweep.adc", "gate voltage"});
  expect_error(R"({"sweep": {"n": [16], "c_node_farad": [1e-13], "adc": ["cosim"]}})",
               {"sweep.adc", "capacitance"});
  expect_error(R"({"sweep": {"n": [16], "a_vt_volt_um": [0.001], "adc": ["cosim"]}})",
               {"sweep.adc", "not 0.001"});
  expect_error(R"({"sweep": {"n": [16], "leakage": [true], "adc": ["cosim"]}})", {"sweep.adc", "leakage"});
  expect_error(R"({"sweep": {"n": [16], "adc": ["sar"]}})", {"sweep.adc[0]", "unknown ADC path \"sar\""});
  const auto cfg = parse(R"({"sweep": {"n": [16, 64], "adc_bits": [8, 12], "a_vt_volt_um": [0, "preset"],
                                       "process": ["2um", "65nm"], "adc": ["ideal", "cosim"]}})");
  EXPECT_EQ(cfg.runs.size(), 2u * 2u * 2u * 2u * 2u);
}

// Every config that ships in testbench/sweeps loads (maps found, plots matching runs, cosim runs
// on chips that are built): a config the docs tell users to run must not fail at its first line.
TEST(SweepConfig, EveryShippedConfigLoads) {
  int loaded = 0;
  for (const auto& entry : std::filesystem::directory_iterator(HFGRID_SWEEPS_DIR)) {
    if (entry.path().extension() != ".json") continue;
    SCOPED_TRACE(entry.path().string());
    const SweepConfig cfg = load_sweep_config(entry.path().string());
    EXPECT_FALSE(cfg.runs.empty());
    ++loaded;
  }
  EXPECT_GE(loaded, 10);
}

TEST(SweepConfig, IdealRunKeysDoNotDependOnTheAdcKey) {
  // Ideal runs keep the keys of the version before the adc key (their CSVs resume); cosim runs differ.
  const auto before = parse(R"({"sweep": {"n": [16], "adc_bits": [8, 10]}})");
  const auto both = parse(R"({"sweep": {"n": [16], "adc_bits": [8, 10], "adc": ["ideal", "cosim"]}})");
  ASSERT_EQ(both.runs.size(), 4u);
  std::set<std::string> ideal, cosim;
  for (const auto& r : both.runs) (r.adc == AdcPath::Ideal ? ideal : cosim).insert(run_key(r, both.settings));
  std::set<std::string> old;
  for (const auto& r : before.runs) old.insert(run_key(r, before.settings));
  EXPECT_EQ(ideal, old);
  EXPECT_EQ(cosim.size(), 2u);
  for (const auto& k : cosim) EXPECT_EQ(old.count(k), 0u);
  EXPECT_EQ(canonical_text(before.runs[0], before.settings).find("adc"), std::string::npos);
}

TEST(SweepCsv, QuotingRoundTrips) {
  const std::vector<std::string> f = {"a", "b,c", "say \"hi\"", "", "x"};
  std::string line = csv_line(f);
  ASSERT_EQ(line.back(), '\n');
  line.pop_back();
  EXPECT_EQ(csv_split(line), f);
}

/// The bytes of a file.
std::string file_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// A CSV path in the process's private temporary folder: NAME.csv.
std::filesystem::path temp_csv(const std::string& name) { return test::process_temp_dir() / (name + ".csv"); }

TEST(SweepCsv, ResumeTruncatesAPartialLastLineAndKnowsTheKeys) {
  const auto path = temp_csv("csv");
  std::filesystem::remove(path);
  std::vector<std::string> row(csv_columns().size(), "1");
  {
    CsvSink s(path.string());
    row[0] = "k1";
    s.append(row);
    row[0] = "k2";
    s.append(row);
  }
  {
    std::ofstream a(path, std::ios::app);
    a << "k3,1,1,1";  // killed mid-write
  }
  std::size_t cut = 0;
  {
    CsvSink s(path.string(), &cut);
    EXPECT_EQ(cut, 8u);
    EXPECT_EQ(s.done(), (std::set<std::string>{"k1", "k2"}));
    row[0] = "k3";
    s.append(row);
  }
  const CsvTable t = read_csv(path.string());
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(t.rows[2][0], "k3");
  // A file that is not a sweep CSV is not touched.
  {
    std::ofstream o(path);
    o << "x,y\n1,2\n";
  }
  EXPECT_THROW(CsvSink(path.string()), InputError);
  std::filesystem::remove(path);
}

TEST(SweepCsv, AFileThatIsNotACsvOfThisSweepIsNeverModified) {
  const auto path = temp_csv("foreign");
  const std::string header = csv_line(csv_columns());
  const std::string row = csv_line(std::vector<std::string>(csv_columns().size(), "1"));
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      // Not ending in a newline: the last line is not cut before the header is refused.
      {"a\nb", {":1: ", "header differs"}},
      // One line without a newline that is not the start of the header (a JSON config).
      {"{\"sweep\": {\"n\": [8]}}", {":1: ", "not the start of a sweep CSV header"}},
      // The header, then a complete row with too few fields, then a partial line.
      {header + row + "k2,1,1\n" + "k3,1", {":3: ", "3 fields, expected"}},
      // The header and a partial line with more fields than a row has.
      {header + std::string(csv_columns().size() + 2, ','), {":2: ", "partial last line", "fields"}},
  };
  for (const auto& [content, fragments] : cases) {
    SCOPED_TRACE(content.substr(0, 60));
    {
      std::ofstream o(path, std::ios::binary | std::ios::trunc);
      o << content;
    }
    std::vector<std::string> parts = fragments;
    parts.push_back("left as it is");
    test::expect_input_error([&] { CsvSink s(path.string()); }, parts, path.string());
    EXPECT_EQ(file_bytes(path), content);
  }
  std::filesystem::remove(path);
}

TEST(SweepCsv, ATornHeaderIsCutLikeATornRow) {
  // The process died inside the write of the header: the file holds a prefix of it.
  const auto path = temp_csv("torn");
  const std::string header = csv_line(csv_columns());
  {
    std::ofstream o(path, std::ios::binary | std::ios::trunc);
    o << header.substr(0, 20);
  }
  std::size_t cut = 0;
  {
    CsvSink s(path.string(), &cut);
    EXPECT_EQ(cut, 20u);
    EXPECT_TRUE(s.done().empty());
  }
  EXPECT_EQ(file_bytes(path), header);
  std::filesystem::remove(path);
}

TEST(SweepCsv, ASecondSinkOnTheSameFileIsRefused) {
  const auto path = temp_csv("lock");
  std::filesystem::remove(path);
  std::vector<std::string> row(csv_columns().size(), "1");
  {
    CsvSink first(path.string());
    first.append(row);
    const std::string before = file_bytes(path);
    // flock(2) locks belong to an open file: a second open in this process conflicts too.
    test::expect_input_error([&] { CsvSink second(path.string()); }, {"in use by another sweep"},
                             path.string());
    EXPECT_EQ(file_bytes(path), before);
  }
  // Closed: the lock is gone with it.
  CsvSink again(path.string());
  EXPECT_EQ(again.done(), (std::set<std::string>{"1"}));
  std::filesystem::remove(path);
}

/// Writes a CSV of the columns of this version without `missing` (one row of distinct values),
/// resumes it, and checks by hand that every column came back in place with its fill.
void expect_migrated(const std::vector<std::pair<std::string, std::string>>& missing,
                     const std::string& tag) {
  const auto path = temp_csv(tag);
  std::vector<std::string> old = csv_columns();
  for (const auto& [name, fill] : missing) old.erase(std::find(old.begin(), old.end(), name));
  std::vector<std::string> row(old.size());
  for (std::size_t i = 0; i < row.size(); ++i) row[i] = "v" + std::to_string(i);
  row[0] = "k1";
  {
    std::ofstream o(path);
    o << csv_line(old) << csv_line(row);
  }
  {
    CsvSink s(path.string());
    EXPECT_TRUE(s.migrated()) << tag;
    EXPECT_EQ(s.done(), (std::set<std::string>{"k1"})) << tag;
  }
  const CsvTable t = read_csv(path.string());
  EXPECT_EQ(t.header, csv_columns()) << tag;
  ASSERT_EQ(t.rows.size(), 1u) << tag;
  for (std::size_t i = 0; i < old.size(); ++i)
    EXPECT_EQ(t.rows[0][t.column(old[i])], row[i]) << tag << " " << old[i];
  for (const auto& [name, fill] : missing) EXPECT_EQ(t.rows[0][t.column(name)], fill) << tag << " " << name;
  {
    CsvSink s(path.string());  // now of this version: nothing to do
    EXPECT_FALSE(s.migrated()) << tag;
  }
  std::filesystem::remove(path);
}

TEST(SweepCsv, CsvsOfEarlierVersionsAreMigratedOnResume) {
  // Before the adc column (and so before every later one), before clamp_topology, and before the
  // goal-expansion columns.
  const std::vector<std::pair<std::string, std::string>> later = {
      {"complete", "0"}, {"rounds", ""}, {"chip_time_s", ""}, {"adcs", "1"}};
  auto v0 = later, v1 = later, v2 = later;
  v0.insert(v0.begin(), {{"adc", "ideal"}, {"clamp_topology", "node"}});
  v1.insert(v1.begin(), {"clamp_topology", "node"});
  expect_migrated(v0, "legacy-v0");
  expect_migrated(v1, "legacy-v1");
  expect_migrated(v2, "legacy-v2");
  // The added columns are where a reader expects them: adc after adc_bits, the topology and
  // complete after leakage, rounds and chip_time_s after validity_percent.
  const auto& c = csv_columns();
  const auto at = [&](const char* n) { return std::find(c.begin(), c.end(), n) - c.begin(); };
  EXPECT_EQ(at("adc"), at("adc_bits") + 1);
  EXPECT_EQ(at("adcs"), at("adc") + 1);
  EXPECT_EQ(at("clamp_topology"), at("leakage") + 1);
  EXPECT_EQ(at("complete"), at("clamp_topology") + 1);
  EXPECT_EQ(at("rounds"), at("validity_percent") + 1);
  EXPECT_EQ(at("chip_time_s"), at("rounds") + 1);
}

// Goal expansion is a dimension of cosim runs with Dirichlet obstacles and a goal; its runs have
// keys of their own and single settles keep theirs.
TEST(SweepConfig, CompleteIsADimensionOfCosimRuns) {
  const auto cfg =
      parse(R"({"sweep": {"n": [16], "adc": ["cosim"], "adc_bits": [8], "complete": [false, true]}})");
  ASSERT_EQ(cfg.runs.size(), 2u);
  EXPECT_FALSE(cfg.runs[0].complete);
  EXPECT_TRUE(cfg.runs[1].complete);
  EXPECT_EQ(canonical_text(cfg.runs[0], cfg.settings).find("complete"), std::string::npos);
  EXPECT_NE(canonical_text(cfg.runs[1], cfg.settings).find(";complete=1"), std::string::npos);
  expect_error(R"({"sweep": {"n": [16], "complete": [true]}})", {"sweep.complete", "cosim"});
  expect_error(R"({"sweep": {"n": [16], "adc": ["cosim"], "adc_bits": [8], "boundary": ["neumann"],
                  "complete": [true]}})",
               {"sweep.complete", "Dirichlet"});
  expect_error(R"({"sweep": {"n": [16], "complete": ["yes"]}})", {"sweep.complete[0]"});
  // parallel converters: cosim only, K dividing n, part of the key when K > 1
  const auto k = parse(R"({"sweep": {"n": [64], "adc": ["cosim"], "adc_bits": [8], "adcs": [1, 16]}})");
  ASSERT_EQ(k.runs.size(), 2u);
  EXPECT_EQ(canonical_text(k.runs[0], k.settings).find("adcs"), std::string::npos);
  EXPECT_NE(canonical_text(k.runs[1], k.settings).find(";adcs=16"), std::string::npos);
  expect_error(R"({"sweep": {"n": [64], "adc": ["cosim"], "adc_bits": [8], "adcs": [3]}})",
               {"sweep.adcs", "divide"});
  expect_error(R"({"sweep": {"n": [64], "adcs": [16]}})", {"sweep.adcs", "cosim"});
}

TEST(SweepPlots, ExponentFitOfAPowerLaw) {
  CsvTable t;
  t.header = csv_columns();
  for (Index n : {16, 32, 64, 128}) {
    std::vector<std::string> r(t.header.size(), "");
    auto set = [&](const std::string& c, const std::string& v) { r[t.column(c)] = v; };
    set("group_key", "g");
    set("n", std::to_string(n));
    set("status", "ok");
    set("settled", "1");
    // t = 3e-9 N^2 log N: the local slope 2 + 1 / ln N, fitted over 16..128.
    const double nn = static_cast<double>(n);
    char buf[2][40];
    std::snprintf(buf[0], sizeof buf[0], "%.17g", 3e-9 * nn * nn * std::log(nn));
    std::snprintf(buf[1], sizeof buf[1], "%.17g", 1e-9 * nn * nn);
    set("settling_time_s", buf[0]);
    set("settle_theory_s", buf[1]);
    t.rows.push_back(r);
  }
  const auto fits = fit_exponents(t);
  ASSERT_EQ(fits.size(), 1u);
  // Closed form: least-squares slope of log(N^2 log N) on log N at N = 16, 32, 64, 128.
  double mx = 0, my = 0;
  for (double n : {16.0, 32.0, 64.0, 128.0}) mx += std::log(n) / 4, my += std::log(n * n * std::log(n)) / 4;
  double sxy = 0, sxx = 0;
  for (double n : {16.0, 32.0, 64.0, 128.0}) {
    sxy += (std::log(n) - mx) * (std::log(n * n * std::log(n)) - my);
    sxx += (std::log(n) - mx) * (std::log(n) - mx);
  }
  EXPECT_NEAR(fits[0].exponent, sxy / sxx, 1e-4);
  EXPECT_NEAR(fits[0].theory_exponent, 2.0, 1e-4);
  EXPECT_EQ(fits[0].points, 4);
}

TEST(SweepPlots, SizeLimitIsTheLastNBeforeValidityDrops) {
  CsvTable t;
  t.header = csv_columns();
  const std::vector<std::pair<Index, double>> pts = {{16, 100.0}, {32, 99.5}, {64, 98.0}, {128, 100.0}};
  for (const auto& [n, v] : pts) {
    std::vector<std::string> r(t.header.size(), "");
    r[t.column("n")] = std::to_string(n);
    r[t.column("status")] = "ok";
    r[t.column("validity_percent")] = std::to_string(v);
    t.rows.push_back(r);
  }
  const auto l = size_limits(t);
  ASSERT_EQ(l.size(), 1u);
  EXPECT_EQ(l[0].n_limit, 32);  // 128 is back above 99%, but validity did not stay there
  EXPECT_EQ(l[0].n_first_fail, 64);
  EXPECT_EQ(l[0].n_max_tested, 128);
  EXPECT_DOUBLE_EQ(l[0].validity_at_limit, 99.5);
  // An edited or foreign CSV: an n that is not an array size is bad input naming its line (the
  // cast of NaN to an integer was undefined behaviour, found by fuzz_sweep_csv).
  t.path = "r.csv";
  for (const std::string bad : {"", "x", "1e30", "-3", "0"}) {
    SCOPED_TRACE(bad);
    t.rows[2][t.column("n")] = bad;
    test::expect_input_error([&] { (void)size_limits(t); }, {"is not an array size"},
                             "r.csv:4: n '" + bad + "'");
  }
}

TEST(SweepPlots, ExponentFitRefusesARowWhoseNIsNotAnArraySize) {
  CsvTable t;
  t.path = "r.csv";
  t.header = csv_columns();
  for (const std::string n : {"16", "32", "nan"}) {
    std::vector<std::string> r(t.header.size(), "");
    r[t.column("group_key")] = "g";
    r[t.column("n")] = n;
    r[t.column("status")] = "ok";
    r[t.column("settled")] = "1";
    r[t.column("settling_time_s")] = "1e-6";
    r[t.column("settle_theory_s")] = "1e-6";
    t.rows.push_back(r);
  }
  test::expect_input_error([&] { (void)fit_exponents(t); }, {"is not an array size"}, "r.csv:4: n 'nan'");
}

}  // namespace
}  // namespace hfgrid::sweep
