// hfgrid sweep: settling-time and resolution sweeps of the emulated analog array (docs/sweeps.md).
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <system_error>
#include <thread>

#include "cli_common.h"
#if HFGRID_HAVE_COSIM
#include "hfgrid/chip/sweep_on_chip.h"
#endif
#include "hfgrid/core/error.h"
#include "hfgrid/sweep/sweep_config.h"
#include "hfgrid/sweep/sweep_driver.h"
#include "hfgrid/sweep/sweep_plots.h"

namespace hfgrid::cli {

namespace {

struct SweepOptions {
  std::string config, out, plots;
  std::string cosim_run;  ///< hidden: run this one adc = cosim run here and print its result
  int jobs = 0;
  bool plots_only = false, dry_run = false;
};

#if HFGRID_HAVE_COSIM
// The child's side of an adc = cosim run (hfgrid/chip/sweep_on_chip.h): one chip in this process, the result
// as one line on stdout. A chip failure is printed (stderr) and exits 1; the parent makes it the
// row's "error: ..." status.
int run_one_on_chip(const sweep::SweepConfig& cfg, const std::string& key) {
  for (const auto& r : cfg.runs) {
    if (sweep::run_key(r, cfg.settings) != key) continue;
    if (r.adc != sweep::AdcPath::Cosim) throw InputError("--cosim-run " + key + ": not an adc = cosim run");
    sweep::RunResult res;
    try {
      res = sweep::run_on_chip(r, cfg.settings);
    } catch (const std::exception& e) {
      note(std::string("cosim run failed: ") + e.what());
      return kFailed;
    }
    std::fputs(sweep::cosim_result_line(res).c_str(), stdout);
    std::fflush(stdout);
    return kOk;
  }
  throw InputError("--cosim-run " + key + ": no run of " + cfg.path + " has this key");
}

#endif

int run_sweep_cmd(const SweepOptions& o) {
  using namespace sweep;
  if (o.jobs < 0) throw InputError("--jobs: must be >= 1 (0: one per core)");
  if (o.plots_only && o.plots.empty()) throw InputError("--plots-only: give the folder with --plots DIR");
  // The whole config is validated before anything runs.
  const SweepConfig cfg = load_sweep_config(o.config);
#if HFGRID_HAVE_COSIM
  if (!o.cosim_run.empty()) return run_one_on_chip(cfg, o.cosim_run);
#else
  if (!o.cosim_run.empty()) throw_unbuilt("--cosim-run (the emulated chip)", "HFGRID_WITH_COSIM");
  for (const auto& r : cfg.runs)
    if (r.adc == AdcPath::Cosim)
      throw_unbuilt(o.config + ": run " + run_key(r, cfg.settings) + " has adc = cosim (the emulated chip)",
                    "HFGRID_WITH_COSIM");
#endif
  const std::string out = o.out.empty() ? std::filesystem::path(o.config).stem().string() + ".csv" : o.out;
  note("sweep: " + o.config + ": " + std::to_string(cfg.runs.size()) + " runs" +
       (cfg.description.empty() ? "" : " (" + cfg.description + ")"));
  if (o.dry_run) {
    for (const auto& r : cfg.runs)
      std::printf("%s %s\n", run_key(r, cfg.settings).c_str(), canonical_text(r, cfg.settings).c_str());
    return kOk;
  }
  int status = kOk;
  if (!o.plots_only) {
    const auto parent = std::filesystem::path(out).parent_path();
    std::error_code fs_err;
    if (!parent.empty() && (std::filesystem::create_directories(parent, fs_err), fs_err))
      throw InputError("--out: cannot create the folder " + parent.string() + ": " + fs_err.message());
    DriverOptions d;
    d.out = out;
    d.jobs = o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    d.tty = ::isatty(STDERR_FILENO) != 0;
#if HFGRID_HAVE_COSIM
    // adc = cosim runs: one child process each (one EmulatedChip per process), its OpenMP team
    // sized like a worker's.
    const int omp_threads =
        std::max(1, static_cast<int>(std::max(1u, std::thread::hardware_concurrency())) / d.jobs);
    // HFGRID_SWEEP_CHILD: another hfgrid to run the children with (and the tests' way to make
    // one fail); default this executable.
    CosimChild child;
    const char* env_child = std::getenv("HFGRID_SWEEP_CHILD");
    std::error_code ec;
    child.executable = env_child && *env_child ? std::string(env_child)
                                               : std::filesystem::read_symlink("/proc/self/exe", ec).string();
    child.config_path = o.config;
    child.omp_threads = omp_threads;
    d.cosim_run = [child](const RunSpec& r, const SweepSettings& st) {
      return run_cosim_child(child, r, st);
    };
#endif
    const DriverSummary s = run_sweep(cfg, d);
    note("sweep: " + out + ": " + std::to_string(s.ran) + " runs done now, " + std::to_string(s.skipped) +
         " already present, " + std::to_string(s.not_settled) + " not settled by t_max_s, " +
         std::to_string(s.errors) + " errors, " + format_duration(s.wall_s) + " wall");
    if (s.errors > 0) status = kFailed;
  }
  if (!o.plots.empty()) {
    const CsvTable table = read_csv(out);
    const auto pngs = write_plots(table, o.plots, cfg.plots, o.config);
    for (const auto& p : pngs) note("sweep: wrote " + p);
    const auto fits = fit_exponents(table);
    for (const auto& f : fits) {
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "  t ~ N^%.2f (theory %.2f, r2 %.3f, N %lld..%lld, %d sizes): ", f.exponent,
                    f.theory_exponent, f.r2, static_cast<long long>(f.n_min), static_cast<long long>(f.n_max),
                    f.points);
      note(buf + f.label);
    }
    note("sweep: growth exponents in " + (std::filesystem::path(o.plots) / "sweep_exponents.csv").string() +
         ", size limits (largest N with validity >= 99%) in " +
         (std::filesystem::path(o.plots) / "sweep_size_limits.csv").string());
  }
  return status;
}

}  // namespace

void add_sweep_command(CLI::App& app, std::function<int()>& run) {
  auto o = std::make_shared<SweepOptions>();
  auto* cmd = app.add_subcommand(
      "sweep",
      "Settling-time and resolution sweeps of the emulated array over a parameter grid (docs/sweeps.md)");
  cmd->add_option("config", o->config, "Sweep configuration (JSON, docs/sweeps.md)")->required();
  cmd->add_option("--out", o->out,
                  "CSV of results, one row per run; resumed when it exists (default: CONFIG stem.csv)");
  cmd->add_option("--plots", o->plots,
                  "Draw the config's plots (its \"plots\" section, or four defaults) with gnuplot, and the "
                  "growth exponents, into DIR");
  cmd->add_option("--jobs", o->jobs, "Runs in parallel (default 0: one per core)")->capture_default_str();
  cmd->add_flag("--plots-only", o->plots_only,
                "Do not run: only draw the plots (--plots DIR) from the existing --out CSV");
  cmd->add_flag("--dry-run", o->dry_run, "Validate and list the runs (run key and parameters), run nothing");
  // The child process of an adc = cosim run (hfgrid/chip/sweep_on_chip.h); not for users, hence no group.
  cmd->add_option("--cosim-run", o->cosim_run, "Run the adc = cosim run with this key here")->group("");
  cmd->callback([o, &run] { run = [o] { return run_sweep_cmd(*o); }; });
}

}  // namespace hfgrid::cli
