// The hfgrid CLI end to end. Fields written by the CLI are compared with an independent CHOLMOD
// solve of the assembled system (Eigen's CHOLMOD wrapper called here, not hfgrid's solver).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <Eigen/CholmodSupport>
#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "hfgrid/core/laplace_system.h"
#include "hfgrid/core/map_io.h"
#include "hfgrid/core/npy.h"
#include "pty_run.h"

namespace hfgrid {
namespace {

using test::run_cli;
using test::source_path;
using test::temp_dir;

const std::string kBerlin = source_path("data/maps/Berlin_1_256.map");

TEST(Cli, VersionAndHelpOnEverySubcommand) {
  auto r = run_cli("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("hfgrid"), std::string::npos);
  for (const char* sub : {"solve", "map"}) {
    r = run_cli(std::string(sub) + " --help");
    EXPECT_EQ(r.code, 0) << sub;
    EXPECT_NE(r.out.find("--"), std::string::npos) << sub;
  }
  EXPECT_EQ(run_cli("").code, 2);
  EXPECT_EQ(run_cli("frobnicate").code, 2);
}

// The optional components (docs/packaging.md): a command or option of one this build was
// configured without exits 2 naming the CMake option that builds it; one it has runs.
TEST(Cli, OptionalComponentsAreThereOrSayWhichOptionBuildsThem) {
  struct Case {
    const char* args;
    bool built;
    const char* option;
  };
  const std::string map = " --map " + kBerlin;
  const Case cases[] = {
      {"emulate", HFGRID_HAVE_EMULATOR != 0, "HFGRID_WITH_SUNDIALS"},
      {"sweep", HFGRID_HAVE_EMULATOR != 0, "HFGRID_WITH_SUNDIALS"},
      {"cosim", HFGRID_HAVE_COSIM != 0, "HFGRID_WITH_COSIM"},
  };
  for (const Case& c : cases) {
    if (c.built) {
      const auto r = run_cli(std::string(c.args) + " --help");
      EXPECT_EQ(r.code, 0) << c.args << ": " << r.err;
      EXPECT_EQ(r.out.find("not built"), std::string::npos) << c.args;
    } else {
      const auto r = run_cli(std::string(c.args) + map);
      EXPECT_EQ(r.code, 2) << c.args;
      EXPECT_NE(r.err.find(std::string("-D") + c.option + "=ON"), std::string::npos)
          << c.args << ": " << r.err;
    }
  }
  // Options of built commands: refused before any work when their component is missing.
  if (!HFGRID_HAVE_COSIM) {
    const auto r = run_cli("plan" + map + " --goal 10,10 --start 20,20 --backend chip");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("-DHFGRID_WITH_COSIM=ON"), std::string::npos) << r.err;
    const auto q = run_cli("react --random 1:1 --backend chip");
    EXPECT_EQ(q.code, 2);
    EXPECT_NE(q.err.find("-DHFGRID_WITH_COSIM=ON"), std::string::npos) << q.err;
  }
  if (!HFGRID_HAVE_MPI) {
    const auto r = run_cli("solve" + map + " --goal 10,10 --mpi");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("-DHFGRID_WITH_MPI=ON"), std::string::npos) << r.err;
  }
}

TEST(Cli, SolveWritesTheFieldThatCholmodGives) {
  const auto dir = temp_dir();
  const auto npy = (dir / "phi.npy").string();
  const auto r =
      run_cli("solve --map " + kBerlin + " --goal 128,127 --method mg --tol 1e-12 --json --out " + npy);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["method"], "mg");
  EXPECT_TRUE(j["converged"].get<bool>());
  EXPECT_LE(j["residual"].get<double>(), 1e-12);
  EXPECT_EQ(j["cells"].get<long>(), 256 * 256);
  for (const char* key : {"iterations", "solve_s", "free_cells"}) EXPECT_TRUE(j.contains(key)) << key;

  Grid g = read_movingai_map(kBerlin);
  g.set(Coord{128, 127}, CellKind::Goal);
  EXPECT_EQ(j["free_cells"].get<long>(), g.count(CellKind::Free));
  const auto sys = assemble_laplace(g);
  Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower> llt(sys.a);
  const Eigen::VectorXd u = llt.solve(sys.b);
  std::vector<Index> extents;
  const auto phi = read_npy_field(npy, &extents);
  ASSERT_EQ(extents, (std::vector<Index>{256, 256}));
  double worst = 0.0;
  for (Index i = 0; i < sys.unknowns(); ++i)
    worst = std::max(worst, std::abs((1.0 - phi[std::size_t(sys.cell_of_unknown[std::size_t(i)])]) - u[i]));
  EXPECT_LT(worst, 1e-9);
}

TEST(Cli, NonConvergenceExitsOne) {
  const auto r = run_cli("solve --map " + kBerlin + " --goal 128,127 --method jacobi --max-iter 5 --json");
  EXPECT_EQ(r.code, 1) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["converged"].get<bool>());
  EXPECT_EQ(j["iterations"].get<long>(), 5);
}

TEST(Cli, BadInputExitsTwoAndSaysWhy) {
  struct Case {
    std::string args, must_mention;
  };
  const Case cases[] = {
      {"solve --map /nonexistent/x.map --goal 1,1", "/nonexistent/x.map"},
      {"solve --map " + kBerlin + " --goal 300,1", "300,1"},
      {"solve --map " + kBerlin + " --goal 1,x", "--goal"},
      {"solve --map " + kBerlin + " --goal 128,127 --bc robin", "robin"},
      {"solve --map " + kBerlin + " --goal 128,127 --method newton", "newton"},
      {"solve --map " + kBerlin + " --goal 128,127 --k 0.3", "--k"},
      {"solve --map " + kBerlin + " --goal 128,127 --bc mixed --k 2", "--k"},
      {"solve --map " + kBerlin + " --goal 128,127 --method sor --omega 2.5", "--omega"},
      {"solve --map " + kBerlin + " --goal 128,127 --periodic 2", "--periodic"},
      {"solve --map " + kBerlin, "--goal"},
      {"map --random 1.5 --size 10,10 --out " + (temp_dir() / "m.npy").string(), "density"},
      {"map --random 0.2 --maze 2 --size 10,10 --out " + (temp_dir() / "m.npy").string(), "exactly one"},
      {"map --empty --size 10,0 --out " + (temp_dir() / "m.npy").string(), "--size"},
  };
  for (const auto& c : cases) {
    const auto r = run_cli(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.must_mention), std::string::npos) << c.args << "\nstderr: " << r.err;
  }
}

TEST(Cli, GoalInAnObstacleIsDroppedWithAWarning) {
  // (105,0) of Berlin_1_256 is checked to be blocked here, independently of the loader.
  const auto text = test::slurp(kBerlin);
  const auto map_start = text.find("map\n") + 4;
  ASSERT_EQ(text[map_start + 105], '@');
  auto r = run_cli("solve --map " + kBerlin + " --goal 105,0 --goal 128,127 --json");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning"), std::string::npos);
  r = run_cli("solve --map " + kBerlin + " --goal 105,0 --json");
  EXPECT_EQ(r.code, 2);
}

TEST(Cli, MapGeneratorWritesWhatSolveReads) {
  const auto npy = (temp_dir() / "maze.npy").string();
  auto r = run_cli("map --maze 2 --size 40,30 --seed 3 --out " + npy);
  ASSERT_EQ(r.code, 0) << r.err;
  const Grid g = read_npy_grid(npy);
  EXPECT_EQ(g.shape().extents(), (std::vector<Index>{40, 30}));
  r = run_cli("solve --map " + npy + " --goal 0,0 --method mg --json");
  // (0,0) may be a wall in the generator's layout; either it solves or it names the goal.
  if (g.at(Coord{0, 0}) == CellKind::Free)
    EXPECT_EQ(r.code, 0) << r.err;
  else
    EXPECT_EQ(r.code, 2);
}

// A file name is bytes, not text: an output path that is not valid UTF-8 is written as given and
// printed in the JSON with its bad byte replaced by U+FFFD (JSON is UTF-8 by definition, RFC 8259 §8.1).
TEST(Cli, NonUtf8OutputPathIsWrittenAndPrintedReplaced) {
  const std::string name = std::string("bad") + static_cast<char>(0xff) + ".npy";
  const auto path = temp_dir() / name;
  const auto r = run_cli("map --empty --size 4,3 --out '" + path.string() + "' --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(path));
  const auto j = nlohmann::json::parse(r.out);
  const std::string out = j.at("out").get<std::string>();
  EXPECT_NE(out.find("bad\xEF\xBF\xBD.npy"), std::string::npos) << out;
  EXPECT_EQ(j.at("cells").get<long>(), 12);
}

// The input limits (docs/maps.md, "Bad input and limits"): a declared size above --max-cells
// (default 2^28) exits 2 naming the option and the limit; --max-cells goes before or after the
// subcommand.
TEST(Cli, MaxCellsLimitsEveryDeclaredSize) {
  const auto out = (temp_dir() / "limit.map").string();
  auto r = run_cli("map --empty --size 20000,20000 --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--size: 20000 x 20000 = 400000000 cells is more than the limit of 268435456 cells"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  r = run_cli("--max-cells 100 map --empty --size 20,20 --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("limit of 100 cells"), std::string::npos) << r.err;
  r = run_cli("map --empty --size 20,20 --out " + out + " --max-cells 400");
  ASSERT_EQ(r.code, 0) << r.err;
  // A map file that is bigger than the limit is refused by its header, before its cells are read.
  r = run_cli("map --from " + out + " --out " + (temp_dir() / "copy.map").string() + " --max-cells 399");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(out + ":4: 20 x 20 = 400 cells is more than the limit of 399 cells"),
            std::string::npos)
      << r.err;
  r = run_cli("--max-cells 0 map --empty --size 2,2 --out " + out);
  EXPECT_EQ(r.code, 2);
  // A device is not a map file: refused at once, nothing read from it.
  const auto dev = temp_dir() / "device.map";
  std::filesystem::remove(dev);
  std::filesystem::create_symlink("/dev/zero", dev);
  r = run_cli("plan --map " + dev.string() + " --goal 0,0 --start 1,1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("is a character device, not a regular file"), std::string::npos) << r.err;
}

TEST(Cli, MapEditClearsAndBlocksBoxesOfACopy) {
  const auto dir = temp_dir();
  const auto in = (dir / "in.npy").string(), out = (dir / "out.npy").string();
  ASSERT_EQ(run_cli("map --random 0.4 --size 20,12 --seed 5 --out " + in).code, 0);
  const auto r =
      run_cli("map --from " + in + " --clear-box 2:5,1:3 --block-box 10:12,0:0 --json --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  const Grid a = read_npy_grid(in), b = read_npy_grid(out);
  ASSERT_EQ(b.shape().extents(), a.shape().extents());
  Index cleared = 0, blocked = 0;
  for (Index y = 0; y < 12; ++y)
    for (Index x = 0; x < 20; ++x) {
      const Coord c{x, y};
      const bool in_clear = x >= 2 && x <= 5 && y >= 1 && y <= 3, in_block = x >= 10 && x <= 12 && y == 0;
      if (in_clear) {
        EXPECT_EQ(b.at(c), CellKind::Free) << x << "," << y;
        cleared += a.at(c) != CellKind::Free;
      } else if (in_block) {
        EXPECT_TRUE(is_blocked(b.at(c))) << x << "," << y;
        blocked += a.at(c) == CellKind::Free;
      } else {
        EXPECT_EQ(b.at(c), a.at(c)) << x << "," << y;
      }
    }
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["cleared"].get<Index>(), cleared);
  EXPECT_EQ(j["blocked"].get<Index>(), blocked);
  // bad boxes: named, nothing written
  for (const std::string bad :
       {"--clear-box 2:5", "--clear-box 5:2,1:3", "--clear-box 0:20,0:3", "--clear-box a:b,1:2"}) {
    const auto e = run_cli("map --from " + in + " " + bad + " --out " + (dir / "bad.npy").string());
    EXPECT_EQ(e.code, 2) << bad;
    EXPECT_NE(e.err.find("--clear-box"), std::string::npos) << e.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "bad.npy")) << bad;
  }
  EXPECT_EQ(run_cli("map --from " + in + " --size 4,4 --out " + out).code, 2);
  EXPECT_EQ(run_cli("map --empty --size 4,4 --clear-box 0:1,0:1 --out " + out).code, 2);
}

TEST(Cli, ReactiveArmDemoKnownMapIsTheTrueMapWithJoint1Cells0To39Cleared) {
  // docs/reactive.md: the shipped known map is made by this command from the shipped true map
  const auto out = (temp_dir() / "known.npy").string();
  const auto r = run_cli("map --from " + source_path("docs/data/react_arm_true.npy") +
                         " --clear-box 0:39,0:63 --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  const Grid made = read_npy_grid(out), shipped = read_npy_grid(source_path("docs/data/react_arm_known.npy"));
  ASSERT_EQ(made.shape().extents(), shipped.shape().extents());
  for (Index c = 0; c < made.size(); ++c) ASSERT_EQ(made[c], shipped[c]) << "cell " << c;
}

TEST(Cli, ReactRandomFamilySummary) {
  // docs/reactive.md: the seeded family through the CLI, digital backend (the rates of the unit tests)
  const auto r = run_cli("react --random 0:20 --max-steps 4000 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["backend"], "digital");
  EXPECT_EQ(j["runs"], 20);
  EXPECT_EQ(j["reached"], 20);
  EXPECT_EQ(j["entered_obstacle"], 0);
  ASSERT_EQ(j["episodes"].size(), 20u);
  long steps = 0;
  for (std::size_t i = 0; i < 20; ++i) {
    const auto& e = j["episodes"][i];
    EXPECT_EQ(e["seed"], i);
    EXPECT_TRUE(e["reached"].get<bool>());
    // start and goal at least 16 cells apart (Manhattan): at least that many half-cell steps / 2
    const long manhattan = std::abs(e["start"][0].get<long>() - e["goal"][0].get<long>()) +
                           std::abs(e["start"][1].get<long>() - e["goal"][1].get<long>());
    EXPECT_GE(manhattan, 16);
    EXPECT_GE(e["path_length"].get<double>(), static_cast<double>(manhattan) - 1.0);
    steps += e["steps"].get<long>();
  }
  EXPECT_EQ(j["steps"].get<long>(), steps);
  // a budget too small to reach anything: every episode fails, exit 1
  const auto tiny = run_cli("react --random 0:3 --max-steps 2 --json");
  EXPECT_EQ(tiny.code, 1) << tiny.err;
  EXPECT_EQ(nlohmann::json::parse(tiny.out)["reached"], 0);
}

// Splits one CSV line of fields without quotes (the digital --scen CSV has none).
std::vector<std::string> csv_cells(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

// plan --scen --csv: one row per query, the same answers as the JSON, the optimal lengths of the
// .scen file (read here), and an output that would overwrite an input is refused untouched.
TEST(Cli, PlanScenCsvHasOneRowPerQueryAgreeingWithTheJsonAndTheScenFile) {
  const auto dir = temp_dir();
  const std::string csv = (dir / "scen.csv").string();
  const std::string scen = kBerlin + ".scen";
  const auto r = run_cli("plan --map " + kBerlin + " --scen " + scen +
                         " --sample 12 --seed 3 --bc mixed --k 0 --k 1 --json --csv " + csv);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.size(), 2u);
  // the .scen file's own lines: bucket map w h sx sy gx gy optimal
  std::vector<std::string> scen_lines;
  {
    std::ifstream in(scen);
    for (std::string l; std::getline(in, l);) scen_lines.push_back(l);
  }
  std::ifstream in(csv, std::ios::binary);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  ASSERT_FALSE(line.empty());
  ASSERT_EQ(line.back(), '\r');  // RFC 4180 line ends
  line.pop_back();
  EXPECT_EQ(line,
            "map,line,bucket,start_x,start_y,goal_x,goal_y,bc,k,reachable,reached,length,optimal_length,"
            "length_ratio,escapes,blocked_crossings,field_s,query_s");
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    ASSERT_EQ(line.back(), '\r');
    line.pop_back();
    const auto c = csv_cells(line);
    ASSERT_EQ(c.size(), 18u) << line;
    EXPECT_EQ(c[0], "Berlin_1_256.map");
    const std::size_t run = rows / 12, q = rows % 12;
    const auto& res = j[run]["results"][q];
    EXPECT_EQ(std::stol(c[1]), res["line"].get<long>());
    EXPECT_EQ(std::stod(c[8]), j[run]["k"].get<double>());
    EXPECT_EQ(c[7], "mixed");
    EXPECT_EQ(c[10], res["reached"].get<bool>() ? "1" : "0");
    EXPECT_NEAR(std::stod(c[11]), res["length"].get<double>(), 1e-12);
    EXPECT_EQ(std::stol(c[14]), res["escapes"].get<long>());
    EXPECT_EQ(c[15], "");  // no --verify: no crossing count
    // against the .scen file's line (1-based line numbers)
    std::stringstream sl(scen_lines.at(static_cast<std::size_t>(std::stol(c[1]) - 1)));
    std::string bucket, map, w, h, sx, sy, gx, gy, opt;
    sl >> bucket >> map >> w >> h >> sx >> sy >> gx >> gy >> opt;
    EXPECT_EQ(c[2], bucket);
    EXPECT_EQ(c[3], sx);
    EXPECT_EQ(c[4], sy);
    EXPECT_EQ(c[5], gx);
    EXPECT_EQ(c[6], gy);
    EXPECT_EQ(std::stod(c[12]), std::stod(opt));
    EXPECT_NEAR(std::stod(c[13]), std::stod(c[11]) / std::stod(opt), 1e-12);
    EXPECT_GE(std::stod(c[16]), 0.0);
    EXPECT_GE(std::stod(c[17]), 0.0);
    ++rows;
  }
  EXPECT_EQ(rows, 24u);

  // --csv without --scen, and over an input (the .scen copied here, so the shipped one is safe)
  EXPECT_EQ(run_cli("plan --map " + kBerlin + " --goal 10,10 --start 20,20 --csv " + csv).code, 2);
  const std::string copy = (dir / "copy.scen").string();
  std::filesystem::copy_file(scen, copy, std::filesystem::copy_options::overwrite_existing);
  const std::string before = test::slurp(copy);
  const auto over = run_cli("plan --map " + kBerlin + " --scen " + copy + " --sample 2 --csv " + copy);
  EXPECT_EQ(over.code, 2);
  EXPECT_NE(over.err.find("is the input"), std::string::npos) << over.err;
  EXPECT_EQ(test::slurp(copy), before);
}

// --jobs: the scenario runner's worker count (one per processor by default), with --scen only.
TEST(Cli, PlanScenJobs) {
  const auto one = run_cli("plan --map " + kBerlin + " --scen " + kBerlin +
                           ".scen --sample 4 --bc mixed --k 0 --k 1 --jobs 1 --json");
  ASSERT_EQ(one.code, 0) << one.err;
  const auto runs = nlohmann::json::parse(one.out);
  ASSERT_EQ(runs.size(), 2u);
  for (const auto& run : runs) {
    EXPECT_EQ(run["reached"], 4) << run.dump();
    EXPECT_EQ(run["failures"], 0) << run.dump();
  }
  const auto bad = run_cli("plan --map " + kBerlin + " --scen " + kBerlin + ".scen --sample 4 --jobs -1");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--jobs: must be >= 1"), std::string::npos) << bad.err;
  const auto alone = run_cli("plan --map " + kBerlin + " --goal 10,10 --start 20,20 --jobs 2");
  EXPECT_EQ(alone.code, 2);
  EXPECT_NE(alone.err.find("--jobs: goes with --scen"), std::string::npos) << alone.err;
}

// --scen-fields: the map factored once for every goal (auto from 8 scenarios on a 2-D map, or
// asked for), or each field solved on its own; both plan every query of the sample.
TEST(Cli, PlanScenFields) {
  const std::string base = "plan --map " + kBerlin + " --scen " + kBerlin + ".scen --bc mixed --k 0.5 --json";
  auto factor_fields = [&](const std::string& extra) {
    const auto r = run_cli(base + extra);
    EXPECT_EQ(r.code, 0) << r.err;
    const auto run = nlohmann::json::parse(r.out);
    EXPECT_EQ(run["failures"], 0) << run.dump();
    EXPECT_EQ(run["factor_note"], "") << run.dump();
    EXPECT_EQ(run["factor_s"].get<double>() > 0.0, run["factor_fields"].get<long>() > 0) << run.dump();
    return run["factor_fields"].get<long>();
  };
  EXPECT_EQ(factor_fields(" --sample 4"), 0);  // auto: too few scenarios to factor
  EXPECT_EQ(factor_fields(" --sample 4 --scen-fields map-factor"), 8);
  EXPECT_EQ(factor_fields(" --sample 8"), 16);
  EXPECT_EQ(factor_fields(" --sample 8 --scen-fields per-scenario"), 0);
  const auto bad = run_cli(base + " --sample 2 --scen-fields cholesky");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--scen-fields: 'cholesky' is not one of auto|per-scenario|map-factor"),
            std::string::npos)
      << bad.err;
  const auto alone = run_cli("plan --map " + kBerlin + " --goal 10,10 --start 20,20 --scen-fields auto");
  EXPECT_EQ(alone.code, 2);
  EXPECT_NE(alone.err.find("--scen-fields: goes with --scen"), std::string::npos) << alone.err;
}

// On a terminal, a long --scen run draws one progress line, redrawn in place and ended; off a
// terminal (every other test here) it writes none.
TEST(Cli, PlanScenShowsProgressOnATerminal) {
  const auto r = test::run_with_tty_stderr(
      {HFGRID_BIN, "plan", "--map", kBerlin, "--scen", kBerlin + ".scen", "--sample", "30", "--seed", "2"});
  ASSERT_EQ(r.code, 0) << r.tty;
  EXPECT_NE(r.tty.find("\rplan --scen ["), std::string::npos) << r.tty;
  EXPECT_NE(r.tty.find("] 30/30 elapsed "), std::string::npos) << r.tty;
  const auto off = run_cli("plan --map " + kBerlin + " --scen " + kBerlin + ".scen --sample 30 --seed 2");
  ASSERT_EQ(off.code, 0) << off.err;
  EXPECT_EQ(off.err.find("\r"), std::string::npos) << off.err;
}

// Metric endpoints and paths on a ROS map with a rotated origin: cells by map_server's rule and
// path_world by REP 103's transform, both computed here from the YAML's numbers.
TEST(Cli, PlanInMetresOnARosMap) {
  const auto dir = temp_dir();
  // 12 x 6 cells, all free but a wall at x = 6 over the upper 5 rows (grid rows 0..4)
  const Index w = 12, h = 6;
  std::string pgm = "P5\n12 6\n255\n";
  for (Index y = 0; y < h; ++y)
    for (Index x = 0; x < w; ++x) pgm.push_back(static_cast<char>(x == 6 && y < 5 ? 0 : 254));
  {
    std::ofstream(dir / "room.pgm", std::ios::binary) << pgm;
    std::ofstream(dir / "room.yaml") << "image: room.pgm\nresolution: 0.25\norigin: [2.0, -1.0, 0.5]\n"
                                        "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  }
  const double r = 0.25, ox = 2.0, oy = -1.0, yaw = 0.5;
  const auto to_world = [&](double x, double y) {  // cell centre coordinates -> metres
    const double lx = (x + 0.5) * r, ly = (static_cast<double>(h) - y - 0.5) * r;
    return std::array<double, 2>{ox + std::cos(yaw) * lx - std::sin(yaw) * ly,
                                 oy + std::sin(yaw) * lx + std::cos(yaw) * ly};
  };
  // the world points of cells (2, 1) and (10, 2), nudged inside them
  const auto s = to_world(2.1, 1.2), g = to_world(9.9, 2.3);
  const std::string map = (dir / "room.yaml").string();
  const auto fmt = [](const std::array<double, 2>& p) {
    return std::to_string(p[0]) + "," + std::to_string(p[1]);
  };
  const auto res =
      run_cli("plan --map " + map + " --start-world " + fmt(s) + " --goal-world " + fmt(g) + " --json");
  ASSERT_EQ(res.code, 0) << res.err;
  const auto j = nlohmann::json::parse(res.out);
  ASSERT_TRUE(j["reached"].get<bool>());
  const auto& path = j["path"];
  const auto& pw = j["path_world"];
  ASSERT_EQ(path.size(), pw.size());
  EXPECT_EQ(path[0][0].get<double>(), 2.0);
  EXPECT_EQ(path[0][1].get<double>(), 1.0);
  EXPECT_EQ(std::lround(path.back()[0].get<double>()), 10);
  EXPECT_EQ(std::lround(path.back()[1].get<double>()), 2);
  for (std::size_t i = 0; i < path.size(); ++i) {
    const auto e = to_world(path[i][0].get<double>(), path[i][1].get<double>());
    EXPECT_NEAR(pw[i][0].get<double>(), e[0], 1e-9) << i;
    EXPECT_NEAR(pw[i][1].get<double>(), e[1], 1e-9) << i;
  }
  // the path goes round the wall's free end (grid row 5)
  bool below = false;
  for (const auto& p : path) below |= p[1].get<double>() > 4.5;
  EXPECT_TRUE(below);

  // outside the map, a map without a frame, and a frame given twice: exit 2, saying why
  const auto out =
      run_cli("plan --map " + map + " --start-world " + fmt(to_world(-3, 2)) + " --goal-world " + fmt(g));
  EXPECT_EQ(out.code, 2);
  EXPECT_NE(out.err.find("outside the map"), std::string::npos) << out.err;
  const auto nf = run_cli("plan --map " + kBerlin + " --start-world 1,1 --goal 5,5");
  EXPECT_EQ(nf.code, 2);
  EXPECT_NE(nf.err.find("no resolution and origin"), std::string::npos) << nf.err;
  const auto twice = run_cli("plan --map " + map + " --resolution 1 --start 2,1 --goal 10,2");
  EXPECT_EQ(twice.code, 2);
  EXPECT_NE(twice.err.find("gives its own resolution"), std::string::npos) << twice.err;
  // --resolution/--origin give a MovingAI map a frame: a point on a cell's lower-left corner is in it
  const auto mv = run_cli("plan --map " + kBerlin +
                          " --resolution 0.5 --origin 10,20 --start-world 126.5,132.5 "
                          "--goal 231,30 --json");
  ASSERT_EQ(mv.code, 0) << mv.err;
  const auto k = nlohmann::json::parse(mv.out);
  EXPECT_EQ(k["path"][0][0].get<double>(), 233.0);  // (126.5 - 10) / 0.5
  EXPECT_EQ(k["path"][0][1].get<double>(), 30.0);   // 255 - (132.5 - 20) / 0.5
  EXPECT_NEAR(k["path_world"][0][0].get<double>(), 126.75, 1e-12);
  EXPECT_NEAR(k["path_world"][0][1].get<double>(), 132.75, 1e-12);
}

}  // namespace
}  // namespace hfgrid
