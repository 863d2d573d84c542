// Planner benchmarks (docs/planner.md): the full field of a 256^2 street map next to log-space
// Gauss-Seidel (the peer), 1024^2 fields (a street map scaled 4x, and a maze), and a typical
// path query on an existing field, and a scenario set one field at a time against run_scenarios.
// Run: hfgrid_bench_planner --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <random>

#include "hfgrid/core/map_generator.h"
#include "hfgrid/core/map_io.h"
#include "hfgrid/planner/planner.h"
#include "hfgrid/planner/scenario_runner.h"
#include "hfgrid/planner/wide_field.h"

namespace hfgrid {
namespace {

const std::string kMap = std::string(HFGRID_MOVINGAI_DIR) + "/Milan_2_256.map";

// The street map with the goal of its last scenario (one of the longest buckets).
Grid street_with_goal(Index scale = 1) {
  const Grid base = read_movingai_map(kMap);
  const auto scen = read_scenarios(kMap + ".scen");
  const Coord goal = scen.back().goal;
  Grid g{GridShape({base.shape().extent(0) * scale, base.shape().extent(1) * scale})};
  for (Index y = 0; y < g.shape().extent(1); ++y)
    for (Index x = 0; x < g.shape().extent(0); ++x)
      g.set(std::vector<Index>{x, y}, base.at(std::vector<Index>{x / scale, y / scale}));
  g.set(std::vector<Index>{goal[0] * scale + scale / 2, goal[1] * scale + scale / 2}, CellKind::Goal);
  return g;
}

Grid maze_with_goal(Index size, Index width) {
  Grid g = generate_maze({size, size}, width);
  g.set(std::vector<Index>{0, 0}, CellKind::Goal);
  return g;
}

// The complete field (PlanningField::compute: everything between the map in memory and the field
// ready for queries) by `solver`: the layered multigrid (the default) or the banded wide Cholesky
// factorisation (the reference, and the method before it).
void field_case(benchmark::State& state, const Grid& g, BoundaryMix mix, WideSolver solver) {
  PlanningFieldStats st;
  for (auto _ : state) {
    PlanningField f = PlanningField::compute(g, mix, 0.5, &st, solver);
    benchmark::DoNotOptimize(f);
  }
  state.counters["free_cells"] = static_cast<double>(g.count(CellKind::Free));
  state.counters["cells"] = static_cast<double>(g.size());
  if (st.solver == WideSolver::Cholesky) {
    state.counters["nnz_L"] = st.nnz_l;
    state.counters["bands"] = st.bands;
  } else {
    state.counters["layers"] = static_cast<double>(st.layers);
    state.counters["solves"] = static_cast<double>(st.solves);
    state.counters["its"] = static_cast<double>(st.iterations);
  }
}

WideSolver solver_arg(std::int64_t a) { return a == 0 ? WideSolver::Multigrid : WideSolver::Cholesky; }

// Milan_2_256 scaled by 1, 2, 4, 8 (256^2 .. 2048^2), Dirichlet and mixed (k = 0.5), by both
// methods side by side; Cholesky up to 1024^2 (2048^2 takes minutes).
void BM_Field_Street(benchmark::State& state) {
  static std::map<Index, Grid> maps;
  const Index n = state.range(0);
  auto it = maps.find(n);
  if (it == maps.end()) it = maps.emplace(n, street_with_goal(n / 256)).first;
  field_case(state, it->second, static_cast<BoundaryMix>(state.range(1)), solver_arg(state.range(2)));
}
BENCHMARK(BM_Field_Street)
    ->ArgNames({"N", "bc(0=D,2=mixed)", "solver(0=mg,1=chol)"})
    ->ArgsProduct({{256}, {0, 2}, {0, 1}})
    ->ArgsProduct({{512, 1024}, {0, 2}, {0, 1}})
    ->ArgsProduct({{2048}, {0, 2}, {0}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(0.5);

void BM_Field_Maze1024(benchmark::State& state) {
  static const Grid g = maze_with_goal(1024, 4);
  field_case(state, g, static_cast<BoundaryMix>(state.range(0)), solver_arg(state.range(1)));
}
BENCHMARK(BM_Field_Maze1024)
    ->ArgNames({"bc(0=D,2=mixed)", "solver(0=mg,1=chol)"})
    ->ArgsProduct({{0, 2}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

// n-D: an empty grid of extent E on every axis (4-D: E^4 cells), the goal at (E/4, ...), the
// ghost ring held at phi = 1 (Dirichlet).
void BM_Field_Empty4D(benchmark::State& state) {
  const Index e = state.range(0);
  Grid g{GridShape({e, e, e, e})};
  g.set(std::vector<Index>{e / 4, e / 4, e / 4, e / 4}, CellKind::Goal);
  field_case(state, g, BoundaryMix::Dirichlet, solver_arg(state.range(1)));
}
BENCHMARK(BM_Field_Empty4D)
    ->ArgNames({"E", "solver(0=mg,1=chol)"})
    ->ArgsProduct({{12}, {0, 1}})
    ->ArgsProduct({{16, 24, 32}, {0}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

// The peer: log-space Gauss-Seidel of Wray et al. 2016 on the Dirichlet problem. Each free cell
// holds v = log u (u = 1 - phi); a sweep sets, in natural order,
//   v_i = log(sum_{j free or goal} exp(v_j)) - log(deg_i)       (eq. (5) of Connolly & Grupen in log form)
// with log-sum-exp, deg_i = 2n (Dirichlet neighbours and the ring contribute u = 0). It stops
// when no value changes by more than `tol` (absolute, in log units) in a sweep.
struct LogGsResult {
  long sweeps = 0;
  bool converged = false;
  std::vector<double> v;
};

LogGsResult log_space_gauss_seidel(const Grid& g, double tol, long max_sweeps, double max_s) {
  const auto& s = g.shape();
  const Index n = g.size();
  const double ninf = -std::numeric_limits<double>::infinity();
  LogGsResult r;
  r.v.assign(static_cast<std::size_t>(n), ninf);
  std::vector<Index> free_cells;
  std::vector<Index> nbrs;  // 2n per free cell, -1 where the neighbour holds u = 0
  const int deg = 2 * s.dims();
  for (Index c = 0; c < n; ++c) {
    if (g[c] == CellKind::Goal) r.v[static_cast<std::size_t>(c)] = 0.0;
    if (g[c] != CellKind::Free) continue;
    free_cells.push_back(c);
    for (int a = 0; a < s.dims(); ++a)
      for (int d = -1; d <= 1; d += 2) {
        const Index nb = s.neighbor(c, a, d);
        nbrs.push_back(nb >= 0 && (g[nb] == CellKind::Free || g[nb] == CellKind::Goal) ? nb : -1);
      }
  }
  const double log_deg = std::log(static_cast<double>(deg));
  const auto t0 = std::chrono::steady_clock::now();
  for (r.sweeps = 1; r.sweeps <= max_sweeps; ++r.sweeps) {
    double change = 0.0;
    for (std::size_t i = 0; i < free_cells.size(); ++i) {
      double m = ninf;
      const Index* nb = nbrs.data() + i * static_cast<std::size_t>(deg);
      for (int j = 0; j < deg; ++j)
        if (nb[j] >= 0) m = std::max(m, r.v[static_cast<std::size_t>(nb[j])]);
      if (m == ninf) continue;
      double sum = 0.0;
      for (int j = 0; j < deg; ++j)
        if (nb[j] >= 0) sum += std::exp(r.v[static_cast<std::size_t>(nb[j])] - m);
      double& v = r.v[static_cast<std::size_t>(free_cells[i])];
      const double nv = m + std::log(sum) - log_deg;
      change = std::max(change, v == ninf ? std::numeric_limits<double>::infinity() : std::abs(nv - v));
      v = nv;
    }
    if (change <= tol) {
      r.converged = true;
      break;
    }
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > max_s) break;
  }
  return r;
}

void BM_LogSpaceGaussSeidel_Street256(benchmark::State& state) {
  static const Grid g = street_with_goal();
  LogGsResult r;
  for (auto _ : state) r = log_space_gauss_seidel(g, 1e-6, 10'000'000, 600.0);
  // agreement with the wide-exponent field (max |log u difference| over free cells)
  const WideField w = solve_wide(g);
  double worst = 0.0;
  for (Index c = 0; c < g.size(); ++c)
    if (g[c] == CellKind::Free && !w.u[static_cast<std::size_t>(c)].is_zero())
      worst = std::max(worst,
                       std::abs(r.v[static_cast<std::size_t>(c)] - w.u[static_cast<std::size_t>(c)].log()));
  state.counters["sweeps"] = static_cast<double>(r.sweeps);
  state.counters["converged"] = r.converged;
  state.counters["max_dlog_vs_wide"] = worst;
}
BENCHMARK(BM_LogSpaceGaussSeidel_Street256)->Unit(benchmark::kMillisecond)->Iterations(1);

// A typical query: random reachable starts on the street map, the field computed once.
void BM_Query_Street256(benchmark::State& state) {
  static const Grid map = read_movingai_map(kMap);
  const Coord goal = read_scenarios(kMap + ".scen").back().goal;
  Planner pl;
  pl.set_grid(map);
  pl.set_goals({goal});
  pl.set_boundary(static_cast<BoundaryMix>(state.range(0)), 0.5);
  pl.compute_field();
  std::vector<Coord> starts;
  std::mt19937_64 rng(42);
  while (starts.size() < 200) {
    const Index c = static_cast<Index>(rng() % static_cast<std::uint64_t>(map.size()));
    if (pl.grid()[c] == CellKind::Free && pl.reachable(c)) starts.push_back(map.shape().coord(c));
  }
  std::size_t i = 0;
  double length = 0.0, failures = 0.0;
  for (auto _ : state) {
    const PlanResult r = pl.plan(starts[i++ % starts.size()]);
    length += r.path.length_cells;
    failures += r.reached ? 0.0 : 1.0;
    benchmark::DoNotOptimize(r);
  }
  state.counters["mean_length_cells"] = length / static_cast<double>(state.iterations());
  state.counters["failures"] = failures;
}
BENCHMARK(BM_Query_Street256)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMicrosecond)
    ->ArgName("bc(0=D,1=N,2=mixed)");

// A scenario set as `make accept` runs it: 40 seeded scenarios of Berlin_1_256 (its Dirichlet
// fields are the slowest of the four maps), mixed, k = 0, 0.5, 1 planned on each field pair.
// variant 0, the peer: one scenario at a time, its two components side by side on two threads
// (PlanningField::compute) and its queries after them. variant 1: run_scenarios, whose workers
// (one per processor) take the components of all scenarios as tasks, each field solved on its own.
// variant 2: run_scenarios with the map factored once for every goal (map_factor.h; the
// factorisation is inside the timed region).
void BM_ScenarioSet_Berlin40(benchmark::State& state) {
  static const std::string path = std::string(HFGRID_MOVINGAI_DIR) + "/Berlin_1_256.map";
  static const Grid map = read_movingai_map(path);
  static const std::vector<Scenario> scen = select_scenarios(read_scenarios(path + ".scen"), 40, 1);
  const std::vector<double> ks{0.0, 0.5, 1.0};
  Index reached = 0;
  for (auto _ : state) {
    reached = 0;
    if (state.range(0) == 0) {
      Planner pl;
      pl.set_grid(map);
      pl.set_boundary(BoundaryMix::Mixed, 0.0);
      for (const auto& s : scen) {
        pl.set_goals({s.goal});
        pl.compute_field();
        const PlanningField base = pl.field();
        for (double k : ks) {
          pl.set_field(base.with_k(k));
          reached += pl.plan(s.start).reached;
        }
      }
    } else {
      const ScenarioFields fields =
          state.range(0) == 1 ? ScenarioFields::PerScenario : ScenarioFields::MapFactor;
      for (const auto& run :
           run_scenarios(map, scen, path + ".scen", BoundaryMix::Mixed, ks, {}, false, {}, 0, fields))
        reached += run.reached;
    }
  }
  if (reached != static_cast<Index>(3 * scen.size())) state.SkipWithError("a scenario was not reached");
  state.counters["s_per_scenario"] =
      benchmark::Counter(static_cast<double>(scen.size()),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ScenarioSet_Berlin40)
    ->ArgNames({"variant(0=one_at_a_time,1=run_scenarios,2=map_factor)"})
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(2);

}  // namespace
}  // namespace hfgrid

BENCHMARK_MAIN();
