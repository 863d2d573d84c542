// The chip options shared by `hfgrid cosim` and `hfgrid plan|react --backend chip`.
#pragma once

#include <CLI/CLI.hpp>
#include <initializer_list>

#include "hfgrid/chip/emulated_session.h"

namespace hfgrid::cli {

/// Adds --array, --adc-bits, --mode, --clock-hz, --model, --process, --mismatch-seed,
/// --ideal-clamps, --gate-code, --settle-cycles, --settle-margin, --plateau-search (and --vcd when
/// `vcd`) bound to the fields of the same names.
void add_chip_options(CLI::App& cmd, EmulatedChipOptions& o, bool vcd);
/// For a command run with --backend digital: InputError "OPT: goes with --backend chip" for the
/// first of add_chip_options' options (--vcd aside) or of `extra` that was given.
void reject_chip_options(const CLI::App& cmd, std::initializer_list<const char*> extra);

}  // namespace hfgrid::cli
