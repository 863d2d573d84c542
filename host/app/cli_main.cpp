// The hfgrid command line: every command registered, the arguments parsed, the chosen command run,
// its errors mapped to exit codes. Compiled twice: into the `hfgrid` executable with the
// commands of the light components only, and into the CLI module with all of them (main.cpp).
#include <iostream>

#include "cli_common.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/input_limits.h"

namespace hfgrid::cli {

int run_main(int argc, char** argv, bool defer_parse_errors) {
  CLI::App app{
      "hfgrid: harmonic-function path planning on grid configuration spaces and the analog\n"
      "resistive-grid chip that computes it (Connolly & Grupen 1993; Tarassenko & Blake 1990)."};
  app.set_version_flag("--version", std::string("hfgrid ") + HFGRID_VERSION);
  app.require_subcommand(1);
  // The input limits (docs/maps.md, "Bad input and limits"), before or after the subcommand.
  app.fallthrough();
  InputLimits limits;
  app.add_option("--max-cells", limits.max_cells,
                 "Largest grid, image or field any input may declare, in cells (default 2^28)")
      ->check(CLI::Range(Index{1}, GridShape::kMaxCells))
      ->capture_default_str();
  app.add_option("--max-text-bytes", limits.max_text_bytes,
                 "Largest config, .scen, YAML, JSON, starts or CSV file read, in bytes (default 2^28)")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1} << 40))
      ->capture_default_str();
  std::function<int()> run;
  add_solve_command(app, run);
  add_map_command(app, run);
#if HFGRID_HAVE_EMULATOR
  add_emulate_command(app, run);
#else
  add_unbuilt_command(app, run, "emulate", "Settle the analog array emulator", "HFGRID_WITH_SUNDIALS");
#endif
  add_plan_command(app, run);
  add_arm_command(app, run);
  add_react_command(app, run);
#if HFGRID_HAVE_COSIM
  add_cosim_command(app, run);
#else
  add_unbuilt_command(app, run, "cosim", "Co-simulate the emulated chip", "HFGRID_WITH_COSIM");
#endif
#if HFGRID_HAVE_EMULATOR
  add_sweep_command(app, run);
#else
  add_unbuilt_command(app, run, "sweep", "Settling-time and resolution sweeps", "HFGRID_WITH_SUNDIALS");
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // an option this build's commands do not know may be one of the module's (main.cpp)
    if (defer_parse_errors && e.get_exit_code() != 0) return kParseDeferred;
    const int code = app.exit(e);  // prints help, version or the parse error
    return code == 0 ? kOk : kBadInput;
  }
  try {
    set_default_input_limits(limits);
    return run();
  } catch (const InputError& e) {
    std::cerr << "hfgrid: error: " << e.what() << "\n";
    return kBadInput;
  } catch (const std::bad_alloc&) {
    std::cerr << "hfgrid: error: out of memory (the grid is too large for this machine)\n";
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "hfgrid: failed: " << e.what() << "\n";
    return kFailed;
  }
}

}  // namespace hfgrid::cli
