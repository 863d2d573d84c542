// MovingAI scenario sets (Sturtevant 2012) through the planner: each scenario is one query with
// its own goal. Used by `hfgrid plan --scen`, `make accept` and the acceptance tests.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "hfgrid/core/map_io.h"
#include "hfgrid/planner/planner.h"

namespace hfgrid {

struct ScenarioResult {
  Scenario scenario;
  bool reachable = false;
  bool reached = false;
  std::string reason;
  Index escapes = 0;
  double length_cells = 0.0;
  double field_s = 0.0;         ///< the scenario's field (both components with Mixed), seconds
  double query_s = 0.0;         ///< this query's path, seconds
  Streamline path;              ///< kept only when asked for
  Index blocked_crossings = 0;  ///< segments crossing a blocked cell (check_crossings; 0 until checked)
};

/// One scenario set at one mixing weight.
struct ScenarioRun {
  BoundaryMix mix = BoundaryMix::Dirichlet;
  double k = 1.0;
  std::vector<ScenarioResult> results;
  Index reached = 0;
  Index failures = 0;              ///< reachable but not reached
  Index escapes = 0;               ///< summed over queries
  double mean_length_ratio = 0.0;  ///< mean of length / optimal_length over reached queries with optimal > 0
  /// Turning angles at the path points of all reached queries (radians; 0 = straight on), and
  /// the total turning per cell of path length.
  double turning_p50_rad = 0.0, turning_p95_rad = 0.0, turning_p99_rad = 0.0, turning_max_rad = 0.0;
  double turning_per_cell_rad = 0.0;
  double field_s =
      0.0;  ///< seconds, summed over the scenarios, each field shared among the weights planned on it
  double query_s = 0.0;  ///< seconds, summed over queries
  /// Seconds spent factoring the map for every goal at once (MapFactor, both components, wall
  /// time), shared by all scenarios and weights and not part of any field_s; 0 without it.
  double factor_s = 0.0;
  /// Component fields taken from the map's factor; the others were solved scenario by scenario.
  Index factor_fields = 0;
  /// Why a component was not factored (MapFactor::make's reason), empty when both were or
  /// none was tried.
  std::string factor_note;
};

/// How run_scenarios makes each scenario's field.
enum class ScenarioFields {
  /// One factorisation of the map per component, every goal's field from it (map_factor.h),
  /// for a 2-D map with at least kMapFactorMinScenarios scenarios; otherwise per scenario.
  Auto,
  /// Every field solved on its own (PlanningField::compute_component).
  PerScenario,
  /// The map's factor whatever the map and the number of scenarios.
  MapFactor,
};
/// "auto", "per-scenario" or "map-factor" (InputError naming `what` otherwise), and back.
ScenarioFields parse_scenario_fields(const std::string& text, const std::string& what);
const char* to_string(ScenarioFields fields);
/// Scenarios from which ScenarioFields::Auto factors a 2-D map: a factorisation costs about two
/// layered fields on a 256^2 street map (docs/performance.md, "Eighth pass").
inline constexpr std::size_t kMapFactorMinScenarios = 8;

/// `n` distinct indices of [0, total) drawn by a seeded partial Fisher-Yates shuffle of
/// std::mt19937_64 (its sequence is fixed by the standard), returned in ascending order; all of
/// them when n >= total.
std::vector<std::size_t> sample_scenarios(std::size_t total, std::size_t n, std::uint64_t seed);
/// The scenarios of sample_scenarios(all.size(), n, seed), in file order; every one without `n`.
std::vector<Scenario> select_scenarios(const std::vector<Scenario>& all, std::optional<std::size_t> n,
                                       std::uint64_t seed);

/// Runs every scenario on `map`. With BoundaryMix::Mixed the two components are solved once per
/// scenario and every weight in `ks` is planned on them; otherwise `ks` is ignored. Scenarios are
/// checked against the map first (check_scenario, errors name `scen_path` and the line).
/// `progress(done, total)` is called after each scenario (all its weights planned), from one
/// thread at a time; `done` counts up, the scenarios finish about in file order.
///
/// `fields` chooses how the fields are made. With a map factor, a component the factor declines
/// (MapFactor::make: underflow, size) and a goal it does not cover are solved per scenario, and
/// ScenarioRun::factor_note says why.
///
/// `jobs` component solves run at once, each on its own thread (0: one per processor); each solve
/// gets processors / jobs threads, at most OpenMP's thread count (OMP_NUM_THREADS). The tasks are the
/// scenarios' components in file order: a scenario's field is made by whichever worker solves its last
/// component, so two workers keep both cores busy although a mixed field's Dirichlet component takes longer
/// than its Neumann one. The results do not depend on which worker takes which task (every component is
/// solved by processors / jobs threads whatever runs beside it, and the sums are taken in scenario order).
/// ScenarioResult::field_s is the field's own time, as PlanningField::compute() would take it: its
/// components' solve times (the longer of the two when two workers run, their sum with one) plus
/// the making of the field from them. With the map's factor a component's time is its two
/// substitutions; the factorisation, made once before the scenarios, is ScenarioRun::factor_s.
std::vector<ScenarioRun> run_scenarios(const Grid& map, const std::vector<Scenario>& scenarios,
                                       const std::string& scen_path, BoundaryMix mix,
                                       const std::vector<double>& ks, const StreamlineParams& params = {},
                                       bool keep_paths = false,
                                       const std::function<void(std::size_t, std::size_t)>& progress = {},
                                       int jobs = 0, ScenarioFields fields = ScenarioFields::Auto);

/// The columns of scenario_csv, in order.
const std::vector<std::string>& scenario_csv_columns();
/// One CSV row per query of `runs` (hfgrid/core/csv.h): map, line, bucket, start_x, start_y,
/// goal_x, goal_y, bc, k, reachable, reached, length, optimal_length, length_ratio (length /
/// optimal_length; empty when not reached or the optimum is 0), escapes, blocked_crossings (empty
/// unless `with_crossings`: check_crossings ran), field_s, query_s. `map` names the map in the
/// first column.
std::string scenario_csv(const std::string& map, const std::vector<ScenarioRun>& runs, bool with_crossings);

/// The independent crossing check (path_check.h) of every reached path of `run` (kept with
/// keep_paths) on `map` with the scenario's goal placed: sets each result's blocked_crossings and
/// returns the number of paths that cross a blocked cell.
Index check_crossings(const Grid& map, ScenarioRun& run);

}  // namespace hfgrid
