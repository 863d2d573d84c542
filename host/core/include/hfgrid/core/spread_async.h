// A std::async thread started on a CPU other than its creator's (the planner's two field
// components, one on each core).
#pragma once

#include <atomic>
#include <future>
#include <memory>
#include <type_traits>
#include <utility>

namespace hfgrid {

namespace detail {
/// The CPU the calling thread runs on, or -1 where it cannot be known.
int current_cpu();
/// Moves the calling thread to an allowed CPU other than `from` (its affinity set to that CPU,
/// then back to its whole mask: a move, not a binding); nothing with one allowed CPU or `from` < 0.
void leave_cpu(int from);
/// sched_yield until `flag` is set, a bounded number of times (a thread that never gets a CPU
/// only costs the wait).
void yield_until(const std::atomic<bool>& flag);
}  // namespace detail

/// std::async(std::launch::async, f), its new thread moved off the caller's CPU before f runs, the
/// caller yielding to it until it has moved. Linux queues a new thread on its creator's CPU, and
/// on a machine whose CPUs share no cache that the kernel knows of (the 2-CPU build VM) leaves it
/// there until the periodic load balancing moves it, milliseconds later: two field components
/// meant for two cores ran on one (docs/performance.md, "Thirteenth pass"; spread_team in
/// parallel_for.h does the same for an OpenMP team).
template <class F>
std::future<std::invoke_result_t<std::decay_t<F>>> spread_async(F&& f) {
  auto moved = std::make_shared<std::atomic<bool>>(false);  // shared: the thread may outlive the wait
  const int from = detail::current_cpu();
  auto fut = std::async(std::launch::async, [moved, from, fn = std::forward<F>(f)]() mutable {
    detail::leave_cpu(from);
    moved->store(true, std::memory_order_release);
    return fn();
  });
  detail::yield_until(*moved);
  return fut;
}

}  // namespace hfgrid
