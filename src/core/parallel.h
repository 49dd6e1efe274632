// A minimal deterministic parallel loop: [0, n) cut into contiguous chunks, one per thread. Only
// for work items that are independent of each other, so results never depend on the thread count.
#pragma once

#include <algorithm>
#include <cstddef>
#include <system_error>
#include <thread>
#include <vector>

#if defined(__linux__)
#include <sched.h>
#endif

namespace fitconnect::detail {

/// The CPUs the calling thread may run on: its affinity mask (taskset, a container's cpuset),
/// which std::thread::hardware_concurrency() ignores (it counts the CPUs online, so a run pinned
/// to one CPU started two threads there). One system call instead of hardware_concurrency()'s
/// three on /sys (first call in a process 20-35 against 60-95 µs here, a tenth of a 100-sample
/// reconstruction).
inline unsigned usable_cpus() {
#if defined(__linux__)
  cpu_set_t set;
  CPU_ZERO(&set);
  // Fails (EINVAL) only on machines of more than CPU_SETSIZE (1024) CPUs: counted as below.
  if (sched_getaffinity(0, sizeof set, &set) == 0) {
    if (const int n = CPU_COUNT(&set); n > 0) return static_cast<unsigned>(n);
  }
#endif
  const unsigned hw = std::thread::hardware_concurrency();
  return hw > 0 ? hw : 1;
}

/// The thread count for Options::threads (0 = all the CPUs the process may use, usable_cpus()).
/// Read once per process, at the first call (docs/performance.md, eleventh round).
inline unsigned resolve_threads(unsigned requested) {
  if (requested > 0) return requested;
  static const unsigned cores = usable_cpus();
  return cores;
}

/// The CPU the calling thread runs on, or -1 where that cannot be known.
inline int current_cpu() {
#if defined(__linux__)
  return sched_getcpu();
#else
  return -1;
#endif
}

/// Called first thing on a new worker thread with the CPU its spawner ran on: if the worker
/// started there too, it moves to another CPU it may use, and then gets its full CPU set back.
/// Linux places a new thread on its parent's CPU (on this 2-vCPU machine every time, measured):
/// there it only runs when the busy parent is preempted, until the load balancer moves one of
/// them, which in a reconstruction of a few milliseconds may be never (docs/performance.md,
/// sixteenth round). Placement only: no effect on results. Best effort, silent if refused.
inline void leave_cpu(int spawner_cpu) {
#if defined(__linux__)
  if (spawner_cpu < 0 || sched_getcpu() != spawner_cpu) return;
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (sched_getaffinity(0, sizeof allowed, &allowed) != 0) return;
  if (!CPU_ISSET(spawner_cpu, &allowed) || CPU_COUNT(&allowed) < 2) return;
  cpu_set_t others = allowed;
  CPU_CLR(spawner_cpu, &others);
  if (sched_setaffinity(0, sizeof others, &others) != 0) return;  // migrates before returning
  sched_setaffinity(0, sizeof allowed, &allowed);
#else
  (void)spawner_cpu;
#endif
}

/// Calls body(begin, end) on disjoint chunks covering [0, n), on up to `threads` threads.
/// Small ranges (< min_chunk items per thread) run on the calling thread.
template <class Body>
void parallel_for(std::size_t n, unsigned threads, Body&& body, std::size_t min_chunk = 4096) {
  const std::size_t t = std::min<std::size_t>(threads, std::max<std::size_t>(1, n / min_chunk));
  if (t <= 1) {
    body(std::size_t{0}, n);
    return;
  }
  std::vector<std::thread> pool;
  pool.reserve(t - 1);
  const std::size_t chunk = (n + t - 1) / t;
  const int cpu = current_cpu();
  for (std::size_t i = 1; i < t; ++i) {
    const std::size_t b = i * chunk, e = std::min(n, b + chunk);
    if (b >= e) continue;
    try {
      pool.emplace_back([&body, b, e, cpu] {
        leave_cpu(cpu);
        body(b, e);
      });
    } catch (const std::system_error&) {
      body(b, e);  // no thread to be had: this chunk here (the items are independent)
    }
  }
  body(std::size_t{0}, std::min(n, chunk));
  for (auto& th : pool) th.join();
}

}  // namespace fitconnect::detail
