#include "hfgrid/planner/scenario_runner.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <random>

#include "hfgrid/core/csv.h"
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

std::vector<ScenarioRun> run_scenarios(const Grid& map, const std::vector<Scenario>& scenarios,
                                       const std::string& scen_path, BoundaryMix mix,
                                       const std::vector<double>& ks, const StreamlineParams& params,
                                       bool keep_paths,
                                       const std::function<void(std::size_t, std::size_t)>& progress) {
  for (const auto& s : scenarios) check_scenario(s, map, scen_path);
  std::vector<double> weights =
      mix == BoundaryMix::Mixed ? ks : std::vector<double>{mix == BoundaryMix::Dirichlet ? 1.0 : 0.0};
  if (weights.empty()) weights.push_back(0.5);
  std::vector<ScenarioRun> runs(weights.size());
  for (std::size_t w = 0; w < weights.size(); ++w) {
    runs[w].mix = mix;
    runs[w].k = weights[w];
  }
  Planner pl;
  pl.set_grid(map);
  pl.set_streamline_params(params);
  pl.set_boundary(mix, mix == BoundaryMix::Mixed ? weights[0] : 0.5);
  std::vector<std::vector<double>> angles(weights.size());
  std::vector<double> turn_sum(weights.size(), 0.0), len_sum(weights.size(), 0.0);
  std::vector<double> ratio_sum(weights.size(), 0.0);
  std::vector<Index> ratio_n(weights.size(), 0);
  for (const auto& s : scenarios) {
    pl.set_goals({s.goal});
    const auto t0 = std::chrono::steady_clock::now();
    pl.compute_field();
    const double field_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const PlanningField base = pl.field();
    for (std::size_t w = 0; w < weights.size(); ++w) {
      if (mix == BoundaryMix::Mixed) pl.set_field(base.with_k(weights[w]));
      const PlanResult r = pl.plan(s.start);
      ScenarioRun& run = runs[w];
      run.field_s += field_s / static_cast<double>(weights.size());
      run.query_s += r.query_s;
      ScenarioResult res;
      res.scenario = s;
      res.reachable = r.reachable;
      res.reached = r.reached;
      res.reason = r.reason;
      res.escapes = r.escapes;
      res.length_cells = r.path.length_cells;
      res.field_s = field_s;
      res.query_s = r.query_s;
      if (keep_paths) res.path = r.path;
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
      run.results.push_back(std::move(res));
    }
    if (progress) progress(static_cast<std::size_t>(&s - scenarios.data()) + 1, scenarios.size());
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
