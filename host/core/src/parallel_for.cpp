#include "hfgrid/core/parallel_for.h"

#if defined(_OPENMP) && defined(__linux__)
#include <sched.h>

#include <atomic>
#include <vector>
#endif

namespace hfgrid::detail {

void place_team(int threads) {
  spread_threads = threads;  // once per team size, whatever happens below
#if defined(_OPENMP) && defined(__linux__)
  if (omp_get_proc_bind() != omp_proc_bind_false) return;  // the user places the threads
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (sched_getaffinity(0, sizeof allowed, &allowed) != 0) return;
  const int mine = sched_getcpu();
  std::vector<int> others;  // the allowed CPUs but the caller's, in order
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &allowed) && c != mine) others.push_back(c);
  if (others.empty()) return;
  std::atomic<int> placed{0};
  // A worker that was just created runs only once the master leaves its CPU: the master yields
  // until every worker has moved (a bounded number of times: a worker that never gets a CPU
  // only costs the wait).
  constexpr int kMaxYields = 100000;
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    if (t == 0) {
      const int workers = omp_get_num_threads() - 1;
      for (int y = 0; y < kMaxYields && placed.load(std::memory_order_acquire) < workers; ++y) sched_yield();
    } else {
      cpu_set_t one;
      CPU_ZERO(&one);
      CPU_SET(others[static_cast<std::size_t>(t - 1) % others.size()], &one);
      if (sched_setaffinity(0, sizeof one, &one) == 0) (void)sched_setaffinity(0, sizeof allowed, &allowed);
      placed.fetch_add(1, std::memory_order_release);
    }
  }
#endif
}

}  // namespace hfgrid::detail
