// The emulator against ngspice on the same netlist (128^2 linear grid, 0 V start, until settled
// to 1 mV), and large arrays to settled. Run: build-*/testbench/bench/hfgrid_bench_emulator
// (docs/analog-model.md has the table). ngspice runs as `ngspice -b -r FILE` on the netlist
// write_spice_netlist() exports; its settling time is read from its output (last crossing of
// max |v - v_op| through 1 mV, against its own .op).
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "hfgrid/core/process.h"
#include "hfgrid/emulator/emulator.h"
#include "hfgrid/emulator/spice_export.h"
#include "private_temp.h"

namespace {

using namespace hfgrid;
using namespace hfgrid::emulator;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// CPU time (user + system) of this process, all threads, seconds (getrusage): the honest number
/// on a shared machine, where wall time depends on the other users' load.
double process_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

/// The 1-minute load average when the benchmark ran.
double load_average() {
  double l[1] = {0.0};
  return getloadavg(l, 1) == 1 ? l[0] : -1.0;
}

/// Settling time from ngspice's transient plot against its operating point.
double ngspice_settling_s(const std::vector<SpicePlot>& plots, double tol) {
  const SpicePlot* tran = nullptr;
  const SpicePlot* op = nullptr;
  for (const auto& p : plots) {
    if (p.name.find("Transient") != std::string::npos) tran = &p;
    if (p.name.find("Operating") != std::string::npos) op = &p;
  }
  if (!tran || !op || op->points.empty()) return NAN;
  std::vector<int> cols;  // node voltages present in both plots
  std::vector<int> opcol;
  for (std::size_t v = 0; v < tran->variables.size(); ++v) {
    const std::string& name = tran->variables[v];
    if (name.rfind("v(n", 0) != 0) continue;
    const int j = op->find(name);
    if (j < 0) continue;
    cols.push_back(static_cast<int>(v));
    opcol.push_back(j);
  }
  const int tcol = tran->find("time");
  std::vector<double> e(tran->points.size(), 0.0);
  for (std::size_t k = 0; k < e.size(); ++k)
    for (std::size_t c = 0; c < cols.size(); ++c)
      e[k] = std::max(e[k], std::fabs(tran->points[k][static_cast<std::size_t>(cols[c])] -
                                      op->points[0][static_cast<std::size_t>(opcol[c])]));
  std::size_t last = e.size();
  for (std::size_t k = 0; k < e.size(); ++k)
    if (e[k] > tol) last = k;
  if (last == e.size()) return 0.0;
  if (last + 1 == e.size()) return INFINITY;
  auto t = [&](std::size_t k) { return tran->points[k][static_cast<std::size_t>(tcol)]; };
  return t(last) + (t(last + 1) - t(last)) * (e[last] - tol) / (e[last] - e[last + 1]);
}

void BM_EmulatorVsNgspice(benchmark::State& state) {
  const Index n = state.range(0);
  const double tol = 1e-3;
  const Grid grid{GridShape({n, n})};
  EmulatorParams p;  // 2um, linear, 0 V start
  double emu_s = 0, ts = 0, ng_s = 0, ts_ng = 0;
  long steps = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    Emulator emu(grid, p);
    const SettleResult r = emu.run_until_settled(tol, 1.0);
    emu_s = seconds_since(t0);
    ts = r.settling_time_s;
    steps = r.steps;
    // The same network for ngspice, to just past the settling time.
    Emulator fresh(grid, p);
    SpiceOptions so;
    so.t_stop_s = 1.05 * ts;
    so.t_step_s = so.t_stop_s / 400;
    so.t_max_step_s = so.t_stop_s / 100;
    so.reltol = std::getenv("HFGRID_BENCH_NGSPICE_RELTOL")
                    ? std::atof(std::getenv("HFGRID_BENCH_NGSPICE_RELTOL"))
                    : 1e-4;
    so.binary_raw = true;  // 16k nodes x every ngspice time point
    const std::string base = (test::process_temp_dir() / ("emulator_" + std::to_string(n))).string();
    write_spice_netlist(base + ".cir", fresh.network(), fresh.voltages(), so);
    const auto t1 = Clock::now();
    ProcessOptions po;
    po.search_path = true;
    po.output_file = base + ".log";
    const ProcessResult rc = run_process({"ngspice", "-b", "-r", base + ".raw", base + ".cir"}, po);
    ng_s = seconds_since(t1);
    if (!rc.ok()) {
      state.SkipWithError("ngspice failed");
      return;
    }
    ts_ng = ngspice_settling_s(read_spice_raw(base + ".raw"), tol);
    state.SetIterationTime(emu_s);
  }
  state.counters["emulator_s"] = emu_s;
  state.counters["ngspice_s"] = ng_s;
  state.counters["speedup"] = ng_s / emu_s;
  state.counters["settle_s"] = ts;
  state.counters["settle_ngspice_s"] = ts_ng;
  state.counters["settle_rel_diff"] = ts / ts_ng - 1.0;
  state.counters["steps"] = static_cast<double>(steps);
}
BENCHMARK(BM_EmulatorVsNgspice)->Arg(128)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);

void BM_EmulatorSettle(benchmark::State& state) {
  const Index n = state.range(0);
  const Grid grid{GridShape({n, n})};
  EmulatorParams p;
  p.linear_solver = state.range(1) ? EmulatorParams::LinearSolver::Krylov : EmulatorParams::LinearSolver::Klu;
  // HFGRID_BENCH_THREADS fixes the Krylov path's OpenMP threads (default: automatic).
  if (const char* t = std::getenv("HFGRID_BENCH_THREADS")) p.threads = std::atoi(t);
  SettleResult r;
  EmulatorStats st;
  double cpu_s = 0.0, wall_s = 0.0;
  for (auto _ : state) {
    const double c0 = process_cpu_s();
    const auto t0 = Clock::now();
    Emulator emu(grid, p);
    r = emu.run_until_settled(1e-3, 1.0);
    st = emu.stats();
    wall_s = seconds_since(t0);
    cpu_s = process_cpu_s() - c0;
  }
  state.counters["wall_s"] = wall_s;
  state.counters["cpu_s"] = cpu_s;
  state.counters["load1"] = load_average();
  state.counters["rhs_evals"] = static_cast<double>(st.rhs_evals);
  state.counters["threads"] = p.threads;
  state.counters["settled"] = r.settled;
  state.counters["settle_s"] = r.settling_time_s;
  state.counters["steps"] = static_cast<double>(r.steps);
  state.counters["lin_iters"] = static_cast<double>(st.lin_iters);
  state.counters["lin_setups"] = static_cast<double>(st.lin_setups);
  state.counters["dc_s"] = st.dc_s;
}
BENCHMARK(BM_EmulatorSettle)
    ->ArgNames({"n", "krylov"})
    ->Args({128, 0})
    ->Args({128, 1})
    ->Args({256, 0})
    ->Args({256, 1})
    ->Args({512, 1})
    ->Args({1024, 1})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
