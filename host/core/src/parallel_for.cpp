#include "hfgrid/core/parallel_for.h"

#include <atomic>
#include <vector>

#include "hfgrid/core/spread_async.h"

#if defined(__linux__)
#include <sched.h>
#endif

namespace hfgrid::detail {

namespace {

// A thread that was just created runs only once its creator leaves their CPU: the creator yields
// until it has moved, at most this many times.
constexpr int kMaxYields = 100000;

#if defined(__linux__)
/// The allowed CPUs but `mine`, in order, and the whole mask; false where it cannot be read.
bool other_cpus(int mine, cpu_set_t& allowed, std::vector<int>& others) {
  CPU_ZERO(&allowed);
  if (sched_getaffinity(0, sizeof allowed, &allowed) != 0) return false;
  others.clear();
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &allowed) && c != mine) others.push_back(c);
  return !others.empty();
}

/// The calling thread to CPU `to` and back to the mask `allowed`.
void move_to(int to, const cpu_set_t& allowed) {
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(to, &one);
  if (sched_setaffinity(0, sizeof one, &one) == 0) (void)sched_setaffinity(0, sizeof allowed, &allowed);
}
#endif

}  // namespace

int current_cpu() {
#if defined(__linux__)
  return sched_getcpu();
#else
  return -1;
#endif
}

void leave_cpu(int from) {
#if defined(__linux__)
  if (from < 0) return;
  cpu_set_t allowed;
  std::vector<int> others;
  if (other_cpus(from, allowed, others)) move_to(others.front(), allowed);
#else
  (void)from;
#endif
}

void yield_until(const std::atomic<bool>& flag) {
#if defined(__linux__)
  for (int y = 0; y < kMaxYields && !flag.load(std::memory_order_acquire); ++y) sched_yield();
#else
  (void)flag;
#endif
}

void place_team(int threads) {
  spread_threads = threads;  // once per team size, whatever happens below
#if defined(_OPENMP) && defined(__linux__)
  if (omp_get_proc_bind() != omp_proc_bind_false) return;  // the user places the threads
  cpu_set_t allowed;
  std::vector<int> others;
  if (!other_cpus(sched_getcpu(), allowed, others)) return;
  std::atomic<int> placed{0};
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    if (t == 0) {
      const int workers = omp_get_num_threads() - 1;
      for (int y = 0; y < kMaxYields && placed.load(std::memory_order_acquire) < workers; ++y) sched_yield();
    } else {
      move_to(others[static_cast<std::size_t>(t - 1) % others.size()], allowed);
      placed.fetch_add(1, std::memory_order_release);
    }
  }
#endif
}

}  // namespace hfgrid::detail
