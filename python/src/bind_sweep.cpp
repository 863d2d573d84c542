// Sweeps (host/sweep/sweep_driver.h, `hfgrid sweep`: host/app/cmd_sweep.cpp): a config's runs into
// a resumable CSV. The co-simulated runs (adc = cosim) each run in a child process, since SystemC
// elaborates one chip per process. The child is the hfgrid executable: cmd_sweep.cpp starts
// /proc/self/exe, which inside Python is the interpreter, so the module finds the executable
// beside itself (sweep_executable) and passes it as CosimChild::executable.
#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <thread>

#include "common.h"
#include "hfgrid/core/error.h"
#include "hfgrid/sweep/sweep_config.h"
#include "hfgrid/sweep/sweep_driver.h"
#if HFGRID_HAVE_COSIM
#include "hfgrid/chip/sweep_on_chip.h"
#endif

namespace hfgrid::python {

namespace {

namespace fs = std::filesystem;

/// The folder of this extension module (dladdr of a function in it).
fs::path module_dir() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&module_dir), &info) == 0 || info.dli_fname == nullptr) return {};
  std::error_code ec;
  const fs::path p = fs::canonical(info.dli_fname, ec);
  return ec ? fs::path(info.dli_fname).parent_path() : p.parent_path();
}

/// The hfgrid executable the co-simulated runs start: $HFGRID_SWEEP_CHILD (which the CLI honours
/// too), else bin/hfgrid of the install (<prefix>/bin beside <prefix>/lib/python3/dist-packages)
/// or of the build tree (build/bin beside build/python), relative to this module.
std::optional<std::string> find_executable() {
  if (const char* env = std::getenv("HFGRID_SWEEP_CHILD"); env && *env) return std::string(env);
  const fs::path dir = module_dir();
  if (dir.empty()) return std::nullopt;
  for (const char* rel : {HFGRID_PY_INSTALL_TO_BIN, HFGRID_PY_BUILD_TO_BIN}) {
    const fs::path exe = (dir / rel / "hfgrid").lexically_normal();
    std::error_code ec;
    if (fs::is_regular_file(exe, ec) && ::access(exe.c_str(), X_OK) == 0) return exe.string();
  }
  return std::nullopt;
}

}  // namespace

void bind_sweep(py::module_& m) {
  m.def(
      "sweep_executable", &find_executable,
      "The hfgrid executable co-simulated sweep runs start ($HFGRID_SWEEP_CHILD, else bin/hfgrid beside the "
      "module's install or build tree), or None.");
  m.def(
      "run_sweep",
      [](const std::string& config, const std::string& out, int jobs, std::optional<std::string> executable) {
        if (jobs < 0) throw InputError("jobs: must be >= 1 (0: one per core)");
        if (out.empty()) throw InputError("out: the CSV to write");
        const sweep::SweepConfig cfg = sweep::load_sweep_config(config);
        sweep::DriverOptions d;
        d.out = out;
        const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
        d.jobs = jobs > 0 ? jobs : cores;
        d.tty = false;
        d.log = [](const std::string&) {};  // progress lines are the CLI's; Python gets the summary
        bool needs_chip = false;
        for (const auto& r : cfg.runs) needs_chip |= r.adc == sweep::AdcPath::Cosim;
#if HFGRID_HAVE_COSIM
        if (needs_chip) {
          sweep::CosimChild child;
          const auto exe = executable ? executable : find_executable();
          if (!exe)
            throw InputError(
                config +
                ": has adc = cosim runs, which run in the hfgrid executable, and none was found beside "
                "the module; pass executable= or set HFGRID_SWEEP_CHILD");
          child.executable = *exe;
          child.config_path = config;
          child.omp_threads = std::max(1, cores / d.jobs);
          d.cosim_run = [child](const sweep::RunSpec& r, const sweep::SweepSettings& st) {
            return run_cosim_child(child, r, st);
          };
        }
#else
        (void)executable;
        if (needs_chip)
          throw InputError(config +
                           ": has adc = cosim runs (the emulated chip): this hfgrid was configured without "
                           "it (cmake -DHFGRID_WITH_COSIM=ON builds it)");
#endif
        const sweep::DriverSummary s = without_gil([&] { return sweep::run_sweep(cfg, d); });
        py::dict r;
        r["total"] = s.total;
        r["skipped"] = s.skipped;
        r["ran"] = s.ran;
        r["not_settled"] = s.not_settled;
        r["errors"] = s.errors;
        r["wall_s"] = s.wall_s;
        return r;
      },
      py::arg("config"), py::arg("out"), py::arg("jobs") = 1, py::arg("executable") = py::none(),
      "Runs a sweep config (docs/sweeps.md) into the CSV `out` (resumed when it exists) on `jobs` threads; "
      "returns "
      "the summary {total, skipped, ran, not_settled, errors, wall_s}. adc = cosim runs start `executable` "
      "(default "
      "sweep_executable()).");
}

}  // namespace hfgrid::python
