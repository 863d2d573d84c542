// The sweep driver: runs every run of a config not yet in the CSV on a pool of std::threads,
// appending each row as it finishes, with a progress bar (terminal) or progress lines.
#pragma once

#include <functional>
#include <string>

#include "hfgrid/core/progress.h"
#include "hfgrid/sweep/sweep_config.h"
#include "hfgrid/sweep/sweep_run.h"

namespace hfgrid::sweep {

struct DriverOptions {
  std::string out;   ///< the CSV (created or resumed)
  int jobs = 1;      ///< worker threads (runs in parallel); each run's OpenMP team is cores / jobs
  bool tty = false;  ///< draw a progress bar with \r (stderr is a terminal) instead of lines
  /// Receives progress text (a line, or a bar redraw starting with '\r'); default: stderr.
  std::function<void(const std::string&)> log;
  /// Runs one adc = cosim run (the CLI: in a child process; a failure is a result with status
  /// "error: ..."). Called from the worker threads; each cosim run is its own job. Unset: such
  /// runs get status "error: ...".
  std::function<RunResult(const RunSpec&, const SweepSettings&)> cosim_run;
};

struct DriverSummary {
  std::size_t total = 0;            ///< runs in the config
  std::size_t skipped = 0;          ///< already in the CSV
  std::size_t ran = 0;              ///< run now
  std::size_t not_settled = 0;      ///< of those, hit t_max_s
  std::size_t errors = 0;           ///< of those, status "error: ..."
  std::size_t truncated_bytes = 0;  ///< of a partial last line, cut on resume
  double wall_s = 0.0;
};

/// Runs the sweep. Throws InputError for an unusable --out, before anything runs: the config
/// file itself, a CSV another sweep holds, a file that is not a CSV of this sweep (see CsvSink).
DriverSummary run_sweep(const SweepConfig& config, const DriverOptions& options);

/// "1h02m", "3m05s", "42s" (hfgrid/core/progress.h).
using hfgrid::format_duration;

}  // namespace hfgrid::sweep
