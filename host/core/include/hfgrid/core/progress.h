// Progress of a long run on a terminal: one line, redrawn in place ("\r"), with a bar, the count,
// the elapsed time and an estimate of the time left. Used by the sweeps, `plan --scen` and
// `emulate`; text goes to a sink the caller chooses (the CLI: stderr, only when it is a terminal).
#pragma once

#include <cstddef>
#include <functional>
#include <string>

#include "hfgrid/core/stopwatch.h"

namespace hfgrid {

/// "12s", "3m05s", "1h02m"; "?" for a negative or non-finite time (an ETA not known yet).
std::string format_duration(double seconds);

class ProgressLine {
 public:
  /// `total` items (0: a run without countable items, shown by its fraction in percent); `sink`
  /// receives each redraw (starting with '\r', the last one ending in '\n').
  ProgressLine(std::string label, std::size_t total, std::function<void(const std::string&)> sink);
  /// `done` of the items finished; `fraction` of the work done (the ETA's weight; items differ in
  /// cost), in [0, 1]. Redraws at most every `min_interval_s` and always on the last item.
  void update(std::size_t done, double fraction, const std::string& detail = "");
  /// For total 0: the fraction done; `last` ends the line. `detail` follows the times.
  void update_fraction(double fraction, bool last, const std::string& detail = "");
  /// update(done, done / total).
  void update(std::size_t done);

  double min_interval_s = 0.25;  ///< seconds between redraws

 private:
  void draw(const std::string& count, double fraction, bool last, const std::string& detail);
  std::string label_;
  std::size_t total_;
  std::function<void(const std::string&)> sink_;
  SteadyClock::time_point start_;
  SteadyClock::time_point last_{};
  bool drawn_ = false;
};

}  // namespace hfgrid
