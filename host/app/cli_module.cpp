// The entry point of the CLI module (main.cpp): the whole command line with every component.
#include "cli_common.h"

extern "C" __attribute__((visibility("default"))) int hfgrid_cli_main(int argc, char** argv) {
  return hfgrid::cli::run_main(argc, argv);
}
