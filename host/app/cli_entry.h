// What the hfgrid executable (main.cpp) and its command modules agree on: the exit codes, the
// answer "this command line is not mine", and the modules' entry point. Free of every library,
// so that the executable links none: the modules load CHOLMOD, OpenBLAS and the rest only after
// main has set up the process (main.cpp).
#pragma once

namespace hfgrid::cli {

/// Exit codes of every subcommand.
enum ExitCode : int {
  kOk = 0,        ///< success
  kFailed = 1,    ///< the computation failed (e.g. did not converge)
  kBadInput = 2,  ///< bad usage or bad input
};

/// run_main's answer, with `defer_parse_errors`, to a command line it cannot parse (nothing was
/// printed or run).
inline constexpr int kParseDeferred = -1;

}  // namespace hfgrid::cli

/// The entry point every command module exports (cli_module.cpp): the light module answers
/// kParseDeferred for a command line it cannot parse, the module of every component never does.
extern "C" int hfgrid_cli_main(int argc, char** argv);
