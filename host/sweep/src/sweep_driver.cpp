// The sweep driver (see sweep_driver.h).
#include "hfgrid/sweep/sweep_driver.h"

#ifdef _OPENMP
#include <omp.h>
#endif

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <thread>

#include "hfgrid/core/csv.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/stopwatch.h"
#include "hfgrid/sweep/sweep_csv.h"
#include "hfgrid/sweep/sweep_run.h"

namespace hfgrid::sweep {

DriverSummary run_sweep(const SweepConfig& cfg, const DriverOptions& opt) {
  const auto t0 = SteadyClock::now();
  auto log = opt.log ? opt.log : [](const std::string& s) { std::cerr << s << std::flush; };
  DriverSummary sum;
  sum.total = cfg.runs.size();
  if (!cfg.path.empty() && same_file(opt.out, cfg.path))
    throw InputError(where(opt.out, 0,
                           "--out is the config file (" + cfg.path +
                               "); the sweep would write its CSV over it: use another --out"));
  CsvSink sink(opt.out, &sum.truncated_bytes);
  if (sum.truncated_bytes > 0)
    log("sweep: " + opt.out + ": cut a partially written last line (" + std::to_string(sum.truncated_bytes) +
        " bytes)\n");
  if (sink.migrated())
    log("sweep: " + opt.out + ": written before the adc column existed: added it (\"ideal\" in every row)\n");

  // Runs that differ only in adc_bits share one array (execute_runs). A group runs whole, even
  // when some of its rows are already present, so that a resumed CSV equals an uninterrupted one.
  // A cosim run is a group of its own (a chip has one ADC width; one process per run).
  std::vector<std::vector<const RunSpec*>> groups;
  {
    std::map<std::string, std::size_t> index;
    for (const RunSpec& r : cfg.runs) {
      const std::string key =
          r.adc == AdcPath::Cosim ? run_key(r, cfg.settings) : bits_group_key(r, cfg.settings);
      const auto [it, fresh] = index.emplace(key, groups.size());
      if (fresh) groups.emplace_back();
      groups[it->second].push_back(&r);
    }
  }
  std::vector<const std::vector<const RunSpec*>*> todo_groups;
  std::size_t todo_runs = 0;
  for (const auto& g : groups) {
    std::size_t missing = 0;
    for (const RunSpec* r : g) missing += sink.done().count(run_key(*r, cfg.settings)) == 0;
    if (missing > 0) todo_groups.push_back(&g);
    todo_runs += missing;
  }
  sum.skipped = sum.total - todo_runs;
  if (sum.skipped > 0)
    log("sweep: resuming " + opt.out + ": " + std::to_string(sum.skipped) + " of " +
        std::to_string(sum.total) + " runs already done\n");
  // Largest arrays first: the pool's tail is then made of short runs (better load balance).
  std::stable_sort(todo_groups.begin(), todo_groups.end(),
                   [](const auto* a, const auto* b) { return a->front()->n > b->front()->n; });

  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int jobs =
      std::max(1, std::min<int>(opt.jobs, static_cast<int>(std::max<std::size_t>(1, todo_groups.size()))));
  // Runs are independent; each worker's OpenMP team (should the emulator use OpenMP) gets
  // cores / jobs threads so that the total stays at the core count.
  const int omp_threads = std::max(1, cores / jobs);

  std::atomic<std::size_t> next{0};
  std::mutex mu;
  std::size_t done = 0;
  double cost_done = 0.0, cost_total = 0.0;
  // ETA weight of a group: its cell count (the settling work grows at least with the cells).
  auto cost = [](const std::vector<const RunSpec*>* g) {
    return static_cast<double>(g->front()->n) * static_cast<double>(g->front()->n);
  };
  for (const auto* g : todo_groups) cost_total += cost(g);

  // On a terminal: one line redrawn in place, every run (the runs are seconds to minutes long).
  ProgressLine tty_line("", todo_runs, log);
  tty_line.min_interval_s = 0.0;
  auto report = [&](const RunSpec& r, const RunResult& res, double group_cost) {
    // under mu
    ++done;
    cost_done += group_cost;
    if (res.status == "not_settled") ++sum.not_settled;
    if (res.status.rfind("error", 0) == 0) ++sum.errors;
    const double el = seconds_since(t0);
    const double eta = cost_done > 0 ? el * std::max(0.0, cost_total - cost_done) / cost_done : NAN;
    const double frac = static_cast<double>(done) / static_cast<double>(todo_runs);
    if (opt.tty) {
      tty_line.update(done, cost_total > 0 ? cost_done / cost_total : frac);
    } else {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.1f s", res.wall_s);
      log("sweep: " + std::to_string(done) + "/" + std::to_string(todo_runs) + " n=" + std::to_string(r.n) +
          " " + to_string(r.boundary).data() + " " + r.map.label() + " " + r.process +
          " B=" + std::to_string(r.adc_bits) + (r.adc == AdcPath::Cosim ? " cosim" : "") + ": " + res.status +
          " (" + buf + "), elapsed " + format_duration(el) + ", ETA " + format_duration(eta) + "\n");
    }
  };

  std::exception_ptr failure;
  auto worker = [&] {
#ifdef _OPENMP
    omp_set_num_threads(omp_threads);
#else
    (void)omp_threads;
#endif
    while (true) {
      const std::size_t gi = next.fetch_add(1);
      if (gi >= todo_groups.size()) return;
      const auto& g = *todo_groups[gi];
      std::vector<RunSpec> specs;
      for (const RunSpec* r : g) specs.push_back(*r);
      std::vector<RunResult> results;
      if (specs.front().adc == AdcPath::Cosim) {
        RunResult r;
        if (opt.cosim_run) {
          try {
            r = opt.cosim_run(specs.front(), cfg.settings);
          } catch (const std::exception& e) {
            r = RunResult{};
            r.status = std::string("error: ") + e.what();
          }
        } else {
          r.status = "error: no co-simulation runner (adc = cosim runs need the hfgrid command)";
        }
        results.push_back(r);
      } else {
        results = execute_runs(specs, cfg.settings);
      }
      std::size_t missing = 0;
      for (const RunSpec* r : g) missing += !sink.has(run_key(*r, cfg.settings));
      try {
        for (std::size_t i = 0; i < g.size(); ++i) {
          if (sink.has(run_key(specs[i], cfg.settings))) continue;
          sink.append(csv_row(specs[i], cfg.settings, results[i]));
          std::lock_guard<std::mutex> lock(mu);
          report(specs[i], results[i], cost(&g) / static_cast<double>(missing));
        }
        sink.sync();  // the group's rows survive a power cut (docs/sweeps.md, "Bad input and limits")
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!failure) failure = std::current_exception();
        next = todo_groups.size();  // stop handing out runs
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  sink.sync();
  sum.ran = done;
  sum.wall_s = seconds_since(t0);
  return sum;
}

}  // namespace hfgrid::sweep
