// The entry point of a CLI module (main.cpp). The light module (the commands of the core, the
// planner, the arm, react and the chip driver) defers the command lines it cannot parse to the
// module of every component where one is built (HFGRID_CLI_LIGHT), which takes the whole command
// line.
#include "cli_common.h"

extern "C" __attribute__((visibility("default"))) int hfgrid_cli_main(int argc, char** argv) {
#ifdef HFGRID_CLI_LIGHT
  return hfgrid::cli::run_main(argc, argv, true);
#else
  return hfgrid::cli::run_main(argc, argv);
#endif
}
