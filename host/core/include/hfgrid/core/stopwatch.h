// Wall-clock time of a run's parts (the `*_s` fields of the reports), on the steady clock: it
// never jumps with the system time.
#pragma once

#include <chrono>

namespace hfgrid {

using SteadyClock = std::chrono::steady_clock;

/// Seconds from `t0` to now.
inline double seconds_since(SteadyClock::time_point t0) {
  return std::chrono::duration<double>(SteadyClock::now() - t0).count();
}

}  // namespace hfgrid
