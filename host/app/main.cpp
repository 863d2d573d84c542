// hfgrid: harmonic-function path planning on grids (Connolly & Grupen 1993) and its analog chip.
//
// This executable links no library of its own: the commands live in two modules it loads with
// dlopen. The light module holds the commands of the core, the planner, the arm, react and the
// chip driver; the module of every component adds the heavy ones (the emulator and sweeps with
// SUNDIALS, the co-simulated chip with SystemC, distributed solves with MPI and hypre), whose
// libraries and static initialisers cost about 30 ms to load, as much as a 512^2 multigrid solve.
// A command line that names a heavy command or option, or asks for help, goes to that module;
// every other one to the light module, which hands on what it cannot parse (the module's error
// message is the one to print).
//
// Loading the commands after main has started lets main set up the process first: OpenBLAS
// (which CHOLMOD calls; hfgrid loads both only when a command first factors a matrix,
// hfgrid/core/suitesparse_library.h) starts its thread pool when it is loaded, and by default its
// threads spin on sched_yield for about 2^28 clock cycles (0.1 s) before they sleep, taking the
// cores from the multigrid's own threads (a 1024^2 solve on two threads: 0.18 s against 0.13 s
// without the spinning; docs/performance.md, "What OpenBLAS costs"). OPENBLAS_THREAD_TIMEOUT=4
// makes them sleep after 2^4 cycles (OpenBLAS's documented minimum; its BLAS calls still use every
// thread); main sets it unless the environment already does.
//
// The multigrid's own OpenMP threads (GCC's libgomp, loaded with the modules) wait for work by
// spinning GOMP_SPINCOUNT times before they sleep (libgomp manual, "GOMP_SPINCOUNT"); the default,
// 300 000 spins, is about 8 ms on this machine. A short process pays that spin where the Linux
// scheduler first queues a new worker thread on the CPU of the master: the master spins in the
// region's barrier for its whole count before it sleeps and lets the worker run, and the next
// region often again until the scheduler has moved one of them. The first two parallel regions
// of a two-thread program took 2.7-13.4 ms together in 12 of 15 runs (0.3-0.7 ms in the others),
// 0.4-1.1 ms in all 15 with 10 000 spins, which is what main sets. `hfgrid solve` of a 1024^2
// map then takes 86 ms against 95-100 ms and the other sizes and methods 5-10 ms less, while the
// solves themselves keep their time (docs/performance.md, "Tenth pass"). main leaves it to the
// environment where that sets GOMP_SPINCOUNT or OMP_WAIT_POLICY (which implies a count of its
// own).
//
// The modules are opened with lazy binding: a function's symbol is looked up at its first call,
// not for every function of every library at load (about 1.5 ms of the start).
#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string_view>

#include "cli_entry.h"

namespace {

/// True when some argument names a heavy command or option (or asks for help, which lists every
/// command's options). Conservative: an argument "chip" anywhere (the value of --backend) loads
/// the module; a mistaken load costs only its time.
bool needs_all(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    for (std::string_view heavy :
         {"emulate", "sweep", "cosim", "chip", "--mpi", "-h", "--help", "--help-all"})
      if (a == heavy) return true;
    if (a.starts_with("--backend=") || a.starts_with("--mpi")) return true;
  }
  return false;
}

/// A module, found through this executable's RUNPATH (the build's lib/, or $ORIGIN/../lib
/// installed), else beside it by path: dlopen searches the RUNPATH of its caller, and where a
/// sanitizer runtime intercepts dlopen the caller is that runtime.
void* open_module(const char* name) {
  if (void* m = dlopen(name, RTLD_LAZY | RTLD_LOCAL)) return m;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return nullptr;
  for (const char* dir : {"lib", HFGRID_CLI_MODULE_LIBDIR}) {
    const auto path = exe.parent_path().parent_path() / dir / name;
    if (void* m = dlopen(path.c_str(), RTLD_LAZY | RTLD_LOCAL)) return m;
  }
  return nullptr;
}

using Main = int (*)(int, char**);

/// Runs the module `name`'s entry point; kFailed with a message when it cannot be loaded.
int run_module(const char* name, int argc, char** argv) {
  if (void* module = open_module(name)) {
    if (auto run = reinterpret_cast<Main>(dlsym(module, "hfgrid_cli_main"))) return run(argc, argv);
  }
  const char* why = dlerror();
  std::cerr << "hfgrid: error: cannot load the CLI module " << name << ": "
            << (why != nullptr ? why : "no entry point") << "\n";
  return hfgrid::cli::kFailed;
}

}  // namespace

int main(int argc, char** argv) {
  setenv("OPENBLAS_THREAD_TIMEOUT", "4", 0);  // before any module loads OpenBLAS (see above)
  // before any module loads libgomp, which reads its environment once, when it is loaded
  if (std::getenv("OMP_WAIT_POLICY") == nullptr) setenv("GOMP_SPINCOUNT", "10000", 0);
#ifdef HFGRID_CLI_MODULE_ALL
  if (needs_all(argc, argv)) return run_module(HFGRID_CLI_MODULE_ALL, argc, argv);
  const int light = run_module(HFGRID_CLI_MODULE_LIGHT, argc, argv);
  return light == hfgrid::cli::kParseDeferred ? run_module(HFGRID_CLI_MODULE_ALL, argc, argv) : light;
#else
  (void)needs_all;  // no heavy component built: the light module takes every command line
  return run_module(HFGRID_CLI_MODULE_LIGHT, argc, argv);
#endif
}
