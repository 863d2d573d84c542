// hfgrid: harmonic-function path planning on grids (Connolly & Grupen 1993) and its analog chip.
//
// The commands of the heavy components (the emulator and sweeps with SUNDIALS, the co-simulated
// chip with SystemC, distributed solves with MPI and hypre) live in a module loaded only when
// the command line asks for one of them: loading those libraries and running their static
// initialisers costs about 30 ms, as much as a 512^2 multigrid solve, and the planner and the
// digital solvers need none of it (docs/performance.md, "Whole process"). Every other command
// line runs the same code compiled into this executable without them; what that code cannot
// parse goes to the module, whose error message is the one to print.
#include <dlfcn.h>

#include <filesystem>
#include <iostream>
#include <string_view>

#include "cli_common.h"

namespace {

#ifdef HFGRID_CLI_MODULE
/// True when some argument names a heavy command or option (or asks for help, which lists every
/// command's options). Conservative: an argument "chip" anywhere (the value of --backend) loads
/// the module; a mistaken load costs only its time.
bool needs_module(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    for (std::string_view heavy :
         {"emulate", "sweep", "cosim", "chip", "--mpi", "-h", "--help", "--help-all"})
      if (a == heavy) return true;
    if (a.starts_with("--backend=") || a.starts_with("--mpi")) return true;
  }
  return false;
}

/// The module, found through this executable's RUNPATH (the build's lib/, or $ORIGIN/../lib
/// installed), else beside it by path: dlopen searches the RUNPATH of its caller, and where a
/// sanitizer runtime intercepts dlopen the caller is that runtime.
void* open_module() {
  if (void* m = dlopen(HFGRID_CLI_MODULE, RTLD_NOW | RTLD_LOCAL)) return m;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return nullptr;
  for (const char* dir : {"lib", HFGRID_CLI_MODULE_LIBDIR}) {
    const auto path = exe.parent_path().parent_path() / dir / HFGRID_CLI_MODULE;
    if (void* m = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL)) return m;
  }
  return nullptr;
}
#endif

}  // namespace

int main(int argc, char** argv) {
#ifdef HFGRID_CLI_MODULE
  // The module also takes every command line the light commands cannot parse: an option of the
  // chip backend given without it, say, has its own error message there.
  const int light =
      needs_module(argc, argv) ? hfgrid::cli::kParseDeferred : hfgrid::cli::run_main(argc, argv, true);
  if (light == hfgrid::cli::kParseDeferred) {
    if (void* module = open_module()) {
      using Main = int (*)(int, char**);
      if (auto run = reinterpret_cast<Main>(dlsym(module, "hfgrid_cli_main"))) return run(argc, argv);
    }
    const char* why = dlerror();
    std::cerr << "hfgrid: error: cannot load the CLI module " << HFGRID_CLI_MODULE << ": "
              << (why != nullptr ? why : "no entry point") << "\n";
    return hfgrid::cli::kFailed;
  }
  return light;
#else
  return hfgrid::cli::run_main(argc, argv);
#endif
}
