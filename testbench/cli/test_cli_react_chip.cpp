// End to end: `hfgrid react --backend chip` — the reactive controller driven by the field read from
// the emulated chip while the reprogrammed array re-settles (docs/reactive.md, "The chip backend"). Each chip
// run is its own process (one EmulatedChip per process). The paths are checked against the true maps read
// here, the sensed cells against the maps, and the chip's final field against CHOLMOD on the final
// model.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "cli_runner.h"
#include "hfgrid/core/field.h"
#include "hfgrid/core/map_io.h"
#include "hfgrid/core/npy.h"

namespace hfgrid::test {
namespace {

struct Fig {
  const char* name;
  const char* start;
  const char* goal;
};
constexpr Fig kFig7{"fig7", "5,24", "43,24"};
constexpr Fig kFig8{"fig8", "4,41", "43,41"};

std::string fig_args(const Fig& f) {
  return std::string("react --map-true ") +
         source_path(std::string("docs/data/react_") + f.name + "_true.map") + " --map-known " +
         source_path(std::string("docs/data/react_") + f.name + "_known.map") + " --start " + f.start +
         " --goal " + f.goal + " --backend chip --json";
}

Coord parse_xy(const std::string& s) {
  const auto c = s.find(',');
  return {std::stol(s.substr(0, c)), std::stol(s.substr(c + 1))};
}

/// Every position of the path stands in a free cell of the true map; the last is the goal's cell.
void expect_path_in_free_space(const nlohmann::json& j, const Grid& truth, const Coord& goal) {
  ASSERT_FALSE(j["path"].empty());
  for (const auto& q : j["path"]) {
    const Coord c{std::lround(q[0].get<double>()), std::lround(q[1].get<double>())};
    ASSERT_TRUE(truth.shape().contains(c)) << q;
    ASSERT_FALSE(is_blocked(truth.at(c))) << "the effector stood in a true obstacle at " << q;
  }
  const auto& last = j["path"].back();
  EXPECT_EQ(std::lround(last[0].get<double>()), goal[0]);
  EXPECT_EQ(std::lround(last[1].get<double>()), goal[1]);
}

/// The sensed cells are obstacles of the true map the known map lacks; returns them.
std::set<Index> check_sensed(const nlohmann::json& j, const Grid& truth, const Grid& known) {
  std::set<Index> cells;
  for (const auto& s : j["sensed"]) {
    const Coord c{s[0].get<Index>(), s[1].get<Index>()};
    EXPECT_TRUE(is_blocked(truth.at(c))) << s << " sensed but free in the true map";
    EXPECT_FALSE(is_blocked(known.at(c))) << s << " sensed but known";
    cells.insert(truth.shape().index(c));
  }
  EXPECT_EQ(static_cast<long>(cells.size()), j["sensed_cells"].get<long>());
  return cells;
}

void run_fig(const Fig& f, const std::string& bc) {
  const Grid truth = read_movingai_map(source_path(std::string("docs/data/react_") + f.name + "_true.map"));
  const Grid known = read_movingai_map(source_path(std::string("docs/data/react_") + f.name + "_known.map"));
  const auto r = run_cli(fig_args(f) + " --chip-bc " + bc);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["reached"].get<bool>()) << j["reason"];
  EXPECT_EQ(j["backend"], "chip");
  expect_path_in_free_space(j, truth, parse_xy(f.goal));
  const auto sensed = check_sensed(j, truth, known);
  EXPECT_GE(sensed.size(), 1u);
  const auto& c = j["chip"];
  EXPECT_EQ(c["obstacles"], bc);
  // one re-programming per step that sensed cells, each followed by settles; the initial settle too
  EXPECT_GE(c["remodels"].get<long>(), 1);
  EXPECT_LE(c["remodels"].get<long>(), static_cast<long>(sensed.size()));
  EXPECT_EQ(c["settles"].get<long>(), c["remodels"].get<long>() + 1)
      << "one settle per change (--chip-step-cycles 0)";
  EXPECT_EQ(c["full_reads"].get<long>(), c["settles"].get<long>());
  EXPECT_GT(c["words_written"].get<long>(), 0);
  EXPECT_GT(c["cycles"].get<long>(), c["settle_cycles"].get<long>());
}

TEST(CliReactChip, Fig7ReachesTheGoalOnTheChipDirichlet) { run_fig(kFig7, "dirichlet"); }
TEST(CliReactChip, Fig8EscapesOverTheTopOnTheChipNeumann) { run_fig(kFig8, "neumann"); }
TEST(CliReactChip, Fig8EscapesOverTheTopOnTheChipDirichlet) { run_fig(kFig8, "dirichlet"); }

// Fig. 7 as the paper runs it: the field is never recomputed (--update none: sensed cells are not
// sent to the chip), the admittance term alone feels around the new obstacles.
TEST(CliReactChip, Fig7WithTheFieldNeverReprogrammed) {
  const Grid truth = read_movingai_map(source_path("docs/data/react_fig7_true.map"));
  const auto r = run_cli(fig_args(kFig7) + " --update none");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["reached"].get<bool>()) << j["reason"];
  expect_path_in_free_space(j, truth, parse_xy(kFig7.goal));
  EXPECT_GT(j["contacts"].get<long>(), 0) << "the new obstacles are felt";
  EXPECT_EQ(j["chip"]["remodels"], 0);
  EXPECT_EQ(j["chip"]["settles"], 1);
  EXPECT_EQ(j["chip"]["full_reads"], 1);
}

// The array re-settles from the old field's voltages after each re-programming: at the end its
// read-out is the settled field of the final model (known + sensed obstacles, the goal), i.e.
// CHOLMOD's phi on that model quantised by the 12-bit ADC, within one LSB (linear channels, ideal
// clamps: the chip's padding of Source cells is the ghost ring held at 1).
void final_field_matches_cholmod(const std::string& bc) {
  const Grid truth = read_movingai_map(source_path("docs/data/react_fig7_true.map"));
  Grid model = read_movingai_map(source_path("docs/data/react_fig7_known.map"));
  const std::string out = (temp_dir() / ("final_" + bc + ".npy")).string();
  const auto r = run_cli(fig_args(kFig7) + " --chip-bc " + bc + " --ideal-clamps --field-out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j["reached"].get<bool>());
  const auto sensed = check_sensed(j, truth, model);
  ASSERT_GE(sensed.size(), 1u) << "the test needs a re-programmed array";
  for (Index c : sensed) model[c] = CellKind::DirichletObstacle;
  model.set_obstacle_kind(bc == "neumann" ? CellKind::NeumannObstacle : CellKind::DirichletObstacle);
  model.set(parse_xy(kFig7.goal), CellKind::Goal);
  const std::vector<double> phi =
      compute_field(model, BoundaryMix::Given, 1.0, Method::Cholmod).field.phi_values();
  std::vector<Index> ext;
  const std::vector<double> u = read_npy_field(out, &ext);
  ASSERT_EQ(ext, (std::vector<Index>{48, 48}));
  int worst = 0, compared = 0;
  for (Index c = 0; c < model.size(); ++c) {
    if (model[c] != CellKind::Free) continue;
    const int ref = std::min(4095, static_cast<int>(std::floor(phi[static_cast<std::size_t>(c)] * 4096.0)));
    const int chip = static_cast<int>(std::lround((1.0 - u[static_cast<std::size_t>(c)]) * 4096.0 - 0.5));
    worst = std::max(worst, std::abs(chip - ref));
    ++compared;
  }
  EXPECT_GT(compared, 1500);
  EXPECT_LE(worst, 1) << "LSB, chip vs CHOLMOD on the final model (" << bc << ")";
}

TEST(CliReactChip, FinalReadoutIsTheSettledFieldOfTheFinalModelNeumann) {
  final_field_matches_cholmod("neumann");
}
TEST(CliReactChip, FinalReadoutIsTheSettledFieldOfTheFinalModelDirichlet) {
  final_field_matches_cholmod("dirichlet");
}

// Analog time per control step shorter than the settle: the array is read near the effector every
// step while it re-settles, and the run still reaches the goal.
TEST(CliReactChip, ShortStepsReadAWindowWhileTheArrayResettles) {
  const Grid truth = read_movingai_map(source_path("docs/data/react_fig8_true.map"));
  const auto r = run_cli(fig_args(kFig8) + " --chip-step-cycles 4");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["reached"].get<bool>());
  expect_path_in_free_space(j, truth, parse_xy(kFig8.goal));
  const auto& c = j["chip"];
  EXPECT_GT(c["window_reads"].get<long>(), 0);
  EXPECT_GT(c["settles"].get<long>(), c["remodels"].get<long>() + 1);
  // every settle but the last of each change is 4 cycles long
  EXPECT_LE(c["settle_cycles"].get<long>(),
            4 * c["settles"].get<long>() + c["initial_bound_cycles"].get<long>());
  // window bursts are 4x4 cells at most
  EXPECT_LE(c["conversions"].get<long>(),
            48 * 48 * c["full_reads"].get<long>() + 16 * c["window_reads"].get<long>());
}

TEST(CliReactChip, RandomFamilyOnOneChip) {
  // seeds 5 and 6 sense hidden obstacles (1 and 5 cells, docs/reactive.md, "The chip backend")
  const auto r = run_cli("react --random 5:2 --max-steps 4000 --backend chip --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["runs"], 2);
  EXPECT_EQ(j["reached"], 2);
  EXPECT_EQ(j["entered_obstacle"], 0);
  ASSERT_EQ(j["episodes"].size(), 2u);
  EXPECT_EQ(j["episodes"][1]["seed"], 6);
  long sensed = 0;
  for (const auto& e : j["episodes"]) {
    sensed += e["sensed_cells"].get<long>();
    EXPECT_TRUE(e["reached"].get<bool>()) << e["status"];
  }
  EXPECT_GE(sensed, 2);
  // one initial settle per episode, one more per re-programming
  EXPECT_EQ(j["chip"]["settles"].get<long>(), 2 + j["chip"]["remodels"].get<long>());
}

// Episodes of the seeded family whose read-out once trapped the controller in a limit cycle
// (docs/reactive.md, "The chip backend"): a plateau of two equal codes between a wall and the
// map's edge (ideal clamps, 44), committed slides against a Neumann field and its concave corners
// (22, 84, 100), and a local maximum of an 8-bit mismatched MOSFET read-out (65). Each must reach
// its goal through free cells; the progress watchdog must have acted in the last two groups.
TEST(CliReactChip, FamilyEpisodesThatOnceCycledReachTheGoal) {
  struct Case {
    const char* seeds;
    const char* options;
    bool watchdog;
  };
  for (const Case& c :
       {Case{"44", "--ideal-clamps", false}, Case{"22", "--chip-bc neumann", false},
        Case{"84", "--chip-bc neumann", true}, Case{"100", "--chip-bc neumann", true},
        Case{"65", "--chip-bc neumann --model mosfet --mismatch-seed 3 --adc-bits 8", true}}) {
    const std::string what = std::string("--random ") + c.seeds + " " + c.options;
    const auto r = run_cli("react --random " + std::string(c.seeds) + " --backend chip --json " + c.options);
    ASSERT_EQ(r.code, 0) << what << "\n" << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["reached"], 1) << what;
    EXPECT_EQ(j["entered_obstacle"], 0) << what;
    EXPECT_LT(j["steps"].get<long>(), 2000) << what;
    if (c.watchdog) {
      EXPECT_GT(j["watchdog_steps"].get<long>(), 0) << what;
    }
  }
}

TEST(CliReactChip, BadInputExits2NamingTheOption) {
  const std::string fig8 = fig_args(kFig8);
  const std::string arm = "react --map-true " + source_path("docs/data/react_arm_true.npy") +
                          " --map-known " + source_path("docs/data/react_arm_known.npy") +
                          " --periodic 0,1 --start 10,10 --goal 40,40 --backend chip";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {fig8 + " --chip-bc sideways", "--chip-bc"},
      {fig8 + " --chip-window 0", "--chip-window"},
      {fig8 + " --update jacobi", "--update"},
      {fig8 + " --array 16", "--map-true"},
      {fig8 + " --settle-cycles 0", "--settle-cycles"},
      {fig8 + " --adc-bits 9", "--adc-bits"},
      {arm, "periodic"},
      {"react --random 1:3 --backend chip --random-size 80", "--random-size"},
      {"react --random x:3", "--random"},
      {"react --random 1:3 --map-true " + source_path("docs/data/react_fig8_true.map"), "--map-true"},
      {"react --random 1:3 --chip-bc dirichlet", "--chip-bc"},
      {"react --map-true " + source_path("docs/data/react_fig8_true.map") + " --start 4,41 --goal 43,41",
       "--map-known"},
  };
  for (const auto& [args, what] : cases) {
    const auto r = run_cli(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(what), std::string::npos) << args << "\n" << r.err;
  }
}

}  // namespace
}  // namespace hfgrid::test
