// hfgrid_bench_process: the whole `hfgrid solve` process (start, read a .npy, set up, solve, print
// the JSON; no picture) next to the solve_s it reports, on the maps of hfgrid_bench_solvers
// ("random": 20 % Dirichlet obstacles, generate_random seed 20240601, the goal at the centre),
// N = 256 .. 2048. Counters: solve_s (the mean of the children's reports), ratio = wall / solve_s,
// and max_rss_MiB, the largest resident set of any child so far (getrusage(RUSAGE_CHILDREN): the
// cases run in increasing size, so it is this case's). Each child is started by posix_spawn
// without a shell (hfgrid/core/process.h). docs/performance.md, "Whole process". BM_ColdPlanMixed:
// one cold `hfgrid plan --bc mixed` query per process on each shared street map, with the field_s
// it reports (docs/performance.md, "Eleventh pass").
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <string>
#include <vector>

#include "hfgrid/core/map_generator.h"
#include "hfgrid/core/map_io.h"
#include "hfgrid/core/npy.h"
#include "hfgrid/core/process.h"

namespace {

using namespace hfgrid;

constexpr std::uint64_t kSeed = 20240601;

/// A scratch folder for the maps, removed at exit.
const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    std::string tmpl = (std::filesystem::temp_directory_path() / "hfgrid-bench-XXXXXX").string();
    if (mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    return std::filesystem::path(tmpl);
  }();
  static const struct Cleanup {
    ~Cleanup() {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  } cleanup;
  return dir;
}

/// The random N x N map with the centre free, as a .npy of cell kinds (written once).
std::string map_path(Index n) {
  static std::map<Index, std::string> paths;
  auto& p = paths[n];
  if (p.empty()) {
    Grid g = generate_random({n, n}, 0.2, kSeed);
    g.set(std::vector<Index>{n / 2, n / 2}, CellKind::Free);
    p = (scratch() / ("random_" + std::to_string(n) + ".npy")).string();
    write_npy_grid(p, g);
  }
  return p;
}

void BM_WholeProcessSolve(benchmark::State& state, std::string method) {
  const Index n = state.range(0);
  const std::string path = map_path(n);
  const std::string goal = std::to_string(n / 2) + "," + std::to_string(n / 2);
  const std::vector<std::string> argv{HFGRID_CLI, "solve",    "--map", path,    "--goal",
                                      goal,       "--method", method,  "--json"};
  ProcessOptions opts;
  opts.capture_output = true;
  double solve_s = 0.0, wall_s = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const ProcessResult r = run_process(argv, opts);
    wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto brace = r.output.find("\n{");
    if (!r.ok() || brace == std::string::npos) {
      state.SkipWithError(("hfgrid solve: " + r.describe() + ": " + r.output).c_str());
      return;
    }
    const auto json = nlohmann::json::parse(r.output.substr(brace + 1));
    if (!json.at("converged").get<bool>()) {
      state.SkipWithError("hfgrid solve did not converge");
      return;
    }
    solve_s += json.at("solve_s").get<double>();
  }
  rusage ru{};
  getrusage(RUSAGE_CHILDREN, &ru);
  const auto its = static_cast<double>(state.iterations());
  state.counters["solve_s"] = solve_s / its;
  state.counters["ratio"] = wall_s / solve_s;
  state.counters["max_rss_MiB"] = static_cast<double>(ru.ru_maxrss) / 1024.0;  // ru_maxrss: KiB
  state.SetLabel(method + " random " + std::to_string(n) + "^2");
}

/// The four shared street maps (HFGRID_MOVINGAI_DIR), by the benchmark's argument.
constexpr const char* kStreetMaps[] = {"Berlin_1_256", "Boston_2_256", "Denver_2_256", "Milan_2_256"};

/// "X,Y" of a scenario's start or goal.
std::string xy(const Coord& c) { return std::to_string(c[0]) + "," + std::to_string(c[1]); }

/// One cold `hfgrid plan` query per process on a street map, the mixed field (k = 0.5) of its last
/// scenario: the field_s it reports (mean, median and largest over the processes) against the
/// issue's 50 ms, and the process's wall time (the benchmark's time).
void BM_ColdPlanMixed(benchmark::State& state) {
  const std::string name = kStreetMaps[state.range(0)];
  const std::string map = std::string(HFGRID_MOVINGAI_DIR) + "/" + name + ".map";
  const Scenario last = read_scenarios(map + ".scen").back();  // the longest bucket
  const std::string start = xy(last.start), goal = xy(last.goal);
  const std::vector<std::string> argv{HFGRID_CLI, "plan", "--map", map,   "--start", start,   "--goal",
                                      goal,       "--bc", "mixed", "--k", "0.5",     "--json"};
  ProcessOptions opts;
  opts.capture_output = true;
  std::vector<double> field_s;
  for (auto _ : state) {
    const ProcessResult r = run_process(argv, opts);
    const auto brace = r.output.find('{');
    if (!r.ok() || brace == std::string::npos) {
      state.SkipWithError(("hfgrid plan: " + r.describe() + ": " + r.output).c_str());
      return;
    }
    const auto json = nlohmann::json::parse(r.output.substr(brace));
    if (!json.at("reached").get<bool>()) {
      state.SkipWithError("hfgrid plan did not reach the goal");
      return;
    }
    field_s.push_back(json.at("field_s").get<double>());
  }
  std::sort(field_s.begin(), field_s.end());
  double sum = 0.0;
  for (double f : field_s) sum += f;
  state.counters["field_ms"] = 1e3 * sum / static_cast<double>(field_s.size());
  state.counters["field_ms_median"] = 1e3 * field_s[field_s.size() / 2];
  state.counters["field_ms_max"] = 1e3 * field_s.back();
  state.SetLabel(name + " mixed k=0.5, last scenario");
}

/// A method's ladder of sizes N (N^2 cells), in milliseconds of real time (the child process's
/// wall time), each size run for at least 2 s.
void ladder(benchmark::internal::Benchmark* b, std::initializer_list<std::int64_t> sizes) {
  for (const std::int64_t n : sizes) b->Arg(n);
  b->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
}

using Bench = benchmark::internal::Benchmark;
BENCHMARK_CAPTURE(BM_WholeProcessSolve, mg, std::string("mg"))->Apply([](Bench* b) {
  ladder(b, {256, 512, 1024, 2048});
});
BENCHMARK_CAPTURE(BM_WholeProcessSolve, cholmod, std::string("cholmod"))->Apply([](Bench* b) {
  ladder(b, {256, 512, 1024});
});
BENCHMARK_CAPTURE(BM_WholeProcessSolve, rbsor, std::string("rbsor"))->Apply([](Bench* b) {
  ladder(b, {256, 1024});
});
// The other relaxations at the target's size (about 1.5 s a process: a random map's short
// correlation length lets them converge in 90-190 sweeps).
BENCHMARK_CAPTURE(BM_WholeProcessSolve, jacobi, std::string("jacobi"))->Apply([](Bench* b) {
  ladder(b, {1024});
});
BENCHMARK_CAPTURE(BM_WholeProcessSolve, gs, std::string("gs"))->Apply([](Bench* b) { ladder(b, {1024}); });
BENCHMARK_CAPTURE(BM_WholeProcessSolve, sor, std::string("sor"))->Apply([](Bench* b) { ladder(b, {1024}); });
BENCHMARK(BM_ColdPlanMixed)->DenseRange(0, 3)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);

}  // namespace

BENCHMARK_MAIN();
