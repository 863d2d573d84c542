#include "hfgrid/planner/scenario_runner.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <exception>
#include <future>
#include <limits>
#include <mutex>
#include <optional>
#include <random>
#include <thread>

#include "hfgrid/core/csv.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/parallel_for.h"
#include "hfgrid/core/spread_async.h"
#include "hfgrid/core/stopwatch.h"
#include "hfgrid/planner/map_factor.h"
#include "hfgrid/planner/path_check.h"

namespace hfgrid {

std::vector<std::size_t> sample_scenarios(std::size_t total, std::size_t n, std::uint64_t seed) {
  std::vector<std::size_t> idx(total);
  for (std::size_t i = 0; i < total; ++i) idx[i] = i;
  if (n >= total) return idx;
  std::mt19937_64 rng(seed);
  for (std::size_t i = 0; i < n; ++i) {
    // j uniform in [i, total) by rejection (no modulo bias, no implementation-defined distribution)
    const std::uint64_t range = total - i;
    const std::uint64_t limit =
        std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % range;
    std::uint64_t r = rng();
    while (r >= limit) r = rng();
    std::swap(idx[i], idx[i + static_cast<std::size_t>(r % range)]);
  }
  idx.resize(n);
  std::sort(idx.begin(), idx.end());
  return idx;
}

ScenarioFields parse_scenario_fields(const std::string& text, const std::string& what) {
  for (ScenarioFields f : {ScenarioFields::Auto, ScenarioFields::PerScenario, ScenarioFields::MapFactor})
    if (text == to_string(f)) return f;
  throw InputError(what + ": '" + text + "' is not one of auto|per-scenario|map-factor");
}

const char* to_string(ScenarioFields fields) {
  switch (fields) {
    case ScenarioFields::Auto: return "auto";
    case ScenarioFields::PerScenario: return "per-scenario";
    case ScenarioFields::MapFactor: return "map-factor";
  }
  return "?";
}

namespace {

constexpr auto uz = [](int i) { return static_cast<std::size_t>(i); };

/// One scenario in flight: its goal's grid, set up by the first of its component tasks to start,
/// and the components, planned on by the task that finishes last.
struct Slot {
  std::once_flag prepared;
  Grid grid;                       ///< the map with the scenario's goal (Planner::set_goals)
  std::atomic<int> pending{0};     ///< component tasks not yet done
  std::array<WideField, 2> comp;   ///< Dirichlet, Neumann
  std::array<double, 2> comp_s{};  ///< their solve times, seconds
  double field_s = 0.0;
  std::vector<PlanResult> results;  ///< per weight
};

}  // namespace

std::vector<ScenarioRun> run_scenarios(const Grid& map, const std::vector<Scenario>& scenarios,
                                       const std::string& scen_path, BoundaryMix mix,
                                       const std::vector<double>& ks, const StreamlineParams& params,
                                       bool keep_paths,
                                       const std::function<void(std::size_t, std::size_t)>& progress,
                                       int jobs, ScenarioFields fields) {
  if (jobs < 0) throw InputError("jobs: must be >= 1 (0: one per processor), got " + std::to_string(jobs));
  for (const auto& s : scenarios) check_scenario(s, map, scen_path);
  std::vector<double> weights =
      mix == BoundaryMix::Mixed ? ks : std::vector<double>{mix == BoundaryMix::Dirichlet ? 1.0 : 0.0};
  if (weights.empty()) weights.push_back(0.5);
  std::vector<ScenarioRun> runs(weights.size());
  for (std::size_t w = 0; w < weights.size(); ++w) {
    runs[w].mix = mix;
    runs[w].k = weights[w];
  }
  // The tasks: each scenario's components (two with Mixed), in scenario order. Every worker takes
  // the next task; the one that completes a scenario's last component makes its field and plans
  // its queries. With two workers a scenario's two components mostly run side by side, and the
  // worker whose component ends first goes on with the next scenario instead of waiting: no core
  // idles while the slower component (usually the Dirichlet one) finishes.
  const std::size_t per = mix == BoundaryMix::Mixed ? 2 : 1;
  const std::size_t tasks = per * scenarios.size();
  const int procs = num_procs();
  const int workers = static_cast<int>(std::max<std::size_t>(
      1, std::min<std::size_t>(tasks, static_cast<std::size_t>(jobs > 0 ? jobs : procs))));
  // threads of each worker's solves: its share of the processors, within OpenMP's thread count
  // (OMP_NUM_THREADS=1 keeps every solve on one thread, also with one worker)
  const int team = std::max(1, std::min(max_threads(), procs / workers));
  // The map's factors (component 0 Dirichlet, 1 Neumann), made before the scenarios start, the
  // two on two threads when there are two workers.
  const bool factored =
      fields == ScenarioFields::MapFactor ||
      (fields == ScenarioFields::Auto && map.dims() == 2 && scenarios.size() >= kMapFactorMinScenarios);
  std::array<std::optional<MapFactor>, 2> factor;
  std::array<std::string, 2> declined;
  double factor_s = 0.0;
  if (factored && !scenarios.empty()) {
    const auto t0 = SteadyClock::now();
    auto make = [&](int c) {
      factor[uz(c)] = MapFactor::make(map, c == 0 ? CellKind::DirichletObstacle : CellKind::NeumannObstacle,
                                      &declined[uz(c)]);
    };
    if (per == 2 && workers >= 2) {
      // the future's destructor waits for the Neumann factor should the Dirichlet one throw
      auto neumann = spread_async([&] { make(1); });
      make(0);
      neumann.get();  // rethrows the Neumann factor's failure
    } else {
      for (int c = 0; c < 2; ++c)
        if (per == 2 || c == (mix == BoundaryMix::Neumann ? 1 : 0)) make(c);
    }
    factor_s = seconds_since(t0);
  }
  std::atomic<Index> factor_fields{0};
  std::vector<Slot> slots(scenarios.size());
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mu;  // guards failure, done and the progress callback
  std::exception_ptr failure;
  std::size_t done = 0;
  auto worker = [&] {
    Planner pl;
    pl.set_grid(map);
    pl.set_streamline_params(params);
    pl.set_boundary(mix, mix == BoundaryMix::Mixed ? weights[0] : 0.5);
    std::size_t pl_scenario = scenarios.size();  // the scenario whose goal pl holds
    auto use = [&](std::size_t si) {
      if (pl_scenario == si) return;
      pl.set_goals({scenarios[si].goal});
      pl_scenario = si;
    };
    const ThreadLimit limit(team);
    try {
      for (std::size_t t; !stop.load() && (t = next.fetch_add(1)) < tasks;) {
        const std::size_t si = t / per;
        const int c = per == 2 ? static_cast<int>(t % 2) : (mix == BoundaryMix::Neumann ? 1 : 0);
        Slot& slot = slots[si];
        std::call_once(slot.prepared, [&] {
          use(si);
          slot.grid = pl.grid();
          slot.pending.store(static_cast<int>(per));
        });
        const auto t0 = SteadyClock::now();
        const std::optional<MapFactor>& mf = factor[static_cast<std::size_t>(c)];
        const Index goal_cell = map.shape().index(scenarios[si].goal);
        if (mf && mf->covers(goal_cell)) {
          slot.comp[static_cast<std::size_t>(c)] = mf->field(goal_cell);
          factor_fields.fetch_add(1);
        } else {
          slot.comp[static_cast<std::size_t>(c)] = PlanningField::compute_component(
              slot.grid, c == 0 ? CellKind::DirichletObstacle : CellKind::NeumannObstacle, team);
        }
        slot.comp_s[static_cast<std::size_t>(c)] = seconds_since(t0);
        if (slot.pending.fetch_sub(1) != 1) continue;  // the other component is still being solved
        const auto t1 = SteadyClock::now();
        const PlanningField base =
            per == 2 ? PlanningField::from_components(slot.grid, std::move(slot.comp[0].u),
                                                      std::move(slot.comp[1].u), weights[0])
                     : PlanningField::from_values(
                           slot.grid, std::move(slot.comp[static_cast<std::size_t>(c)].u), c == 1);
        // the components side by side when there are workers for both, one after the other otherwise
        const double solves_s =
            workers >= 2 ? std::max(slot.comp_s[0], slot.comp_s[1]) : slot.comp_s[0] + slot.comp_s[1];
        slot.field_s = solves_s + seconds_since(t1);
        slot.grid = Grid();
        use(si);
        for (double k : weights) {
          pl.set_field(mix == BoundaryMix::Mixed ? base.with_k(k) : base);
          slot.results.push_back(pl.plan(scenarios[si].start));
        }
        const std::lock_guard lock(mu);
        ++done;
        if (progress) progress(done, scenarios.size());
      }
    } catch (...) {
      const std::lock_guard lock(mu);
      if (!failure) failure = std::current_exception();
      stop.store(true);
    }
  };
  if (workers == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (int i = 0; i < workers; ++i) pool.emplace_back(worker);
    for (auto& th : pool) th.join();
  }
  if (failure) std::rethrow_exception(failure);

  std::string factor_note;
  for (int c = 0; c < 2; ++c)
    if (!declined[uz(c)].empty())
      factor_note += std::string(factor_note.empty() ? "" : "; ") + (c == 0 ? "dirichlet" : "neumann") +
                     " component not factored: " + declined[uz(c)];
  for (ScenarioRun& run : runs) {
    run.factor_s = factor_s;
    run.factor_fields = factor_fields.load();
    run.factor_note = factor_note;
  }
  std::vector<std::vector<double>> angles(weights.size());
  std::vector<double> turn_sum(weights.size(), 0.0), len_sum(weights.size(), 0.0);
  std::vector<double> ratio_sum(weights.size(), 0.0);
  std::vector<Index> ratio_n(weights.size(), 0);
  for (std::size_t si = 0; si < scenarios.size(); ++si) {
    const Scenario& s = scenarios[si];
    Slot& slot = slots[si];
    for (std::size_t w = 0; w < weights.size(); ++w) {
      PlanResult& r = slot.results[w];
      ScenarioRun& run = runs[w];
      run.field_s += slot.field_s / static_cast<double>(weights.size());
      run.query_s += r.query_s;
      ScenarioResult res;
      res.scenario = s;
      res.reachable = r.reachable;
      res.reached = r.reached;
      res.reason = r.reason;
      res.escapes = r.escapes;
      res.length_cells = r.path.length_cells;
      res.field_s = slot.field_s;
      res.query_s = r.query_s;
      if (r.reached) ++run.reached;
      if (r.reachable && !r.reached) ++run.failures;
      run.escapes += r.escapes;
      if (r.reached) {
        for (double a : turning_angles(r.path, map.shape(), 1e-9)) {
          angles[w].push_back(a);
          turn_sum[w] += a;
        }
        len_sum[w] += r.path.length_cells;
      }
      if (r.reached && s.optimal_length > 0.0) {
        ratio_sum[w] += r.path.length_cells / s.optimal_length;
        ++ratio_n[w];
      }
      if (keep_paths) res.path = std::move(r.path);
      run.results.push_back(std::move(res));
    }
    slot.results = {};
  }
  for (std::size_t w = 0; w < weights.size(); ++w) {
    ScenarioRun& run = runs[w];
    run.mean_length_ratio = ratio_n[w] > 0 ? ratio_sum[w] / static_cast<double>(ratio_n[w]) : 0.0;
    auto& a = angles[w];
    if (!a.empty()) {
      std::sort(a.begin(), a.end());
      auto q = [&](double f) {
        return a[std::min(a.size() - 1, static_cast<std::size_t>(f * static_cast<double>(a.size())))];
      };
      run.turning_p50_rad = q(0.5);
      run.turning_p95_rad = q(0.95);
      run.turning_p99_rad = q(0.99);
      run.turning_max_rad = a.back();
    }
    run.turning_per_cell_rad = len_sum[w] > 0.0 ? turn_sum[w] / len_sum[w] : 0.0;
  }
  return runs;
}

std::vector<Scenario> select_scenarios(const std::vector<Scenario>& all, std::optional<std::size_t> n,
                                       std::uint64_t seed) {
  std::vector<Scenario> out;
  for (std::size_t i : sample_scenarios(all.size(), n.value_or(all.size()), seed)) out.push_back(all[i]);
  return out;
}

Index check_crossings(const Grid& map, ScenarioRun& run) {
  Index crossing_paths = 0;
  for (auto& r : run.results) {
    if (!r.reached) continue;
    Grid g = map;
    g.set(r.scenario.goal, CellKind::Goal);
    r.blocked_crossings = blocked_crossings(g, r.path);
    crossing_paths += r.blocked_crossings > 0;
  }
  return crossing_paths;
}

const std::vector<std::string>& scenario_csv_columns() {
  static const std::vector<std::string> columns = {"map",
                                                   "line",
                                                   "bucket",
                                                   "start_x",
                                                   "start_y",
                                                   "goal_x",
                                                   "goal_y",
                                                   "bc",
                                                   "k",
                                                   "reachable",
                                                   "reached",
                                                   "length",
                                                   "optimal_length",
                                                   "length_ratio",
                                                   "escapes",
                                                   "blocked_crossings",
                                                   "field_s",
                                                   "query_s"};
  return columns;
}

std::string scenario_csv(const std::string& map, const std::vector<ScenarioRun>& runs, bool with_crossings) {
  CsvText csv(scenario_csv_columns());
  for (const ScenarioRun& run : runs)
    for (const ScenarioResult& r : run.results) {
      const Scenario& s = r.scenario;
      const bool ratio = r.reached && s.optimal_length > 0.0;
      csv.add_row({map, std::to_string(s.line), std::to_string(s.bucket), std::to_string(s.start[0]),
                   std::to_string(s.start[1]), std::to_string(s.goal[0]), std::to_string(s.goal[1]),
                   std::string(to_string(run.mix)), csv_number(run.k), r.reachable ? "1" : "0",
                   r.reached ? "1" : "0", r.reached ? csv_number(r.length_cells) : "",
                   csv_number(s.optimal_length), ratio ? csv_number(r.length_cells / s.optimal_length) : "",
                   std::to_string(r.escapes), with_crossings ? std::to_string(r.blocked_crossings) : "",
                   csv_number(r.field_s), csv_number(r.query_s)});
    }
  return csv.text();
}

}  // namespace hfgrid
