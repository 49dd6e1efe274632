// bench/machine_state: how the two cores of this VM relate right now, so that a timing can be
// labelled with the state it was taken in (docs/performance.md, twentieth round). The two vCPUs
// of this machine are not always two cores: within one session the same binary pair gave fish in
// 27 ms, and half an hour later in 34 ms, with no other process running. Two figures tell the
// states apart:
//   - the round trip of a cache line between CPU 0 and CPU 1 (two threads pinned, taking turns
//     writing one atomic): what each fit handed over by the helper thread pays;
//   - the slowdown of a one-thread reconstruction when both CPUs run one at once, against one
//     alone: 1.0 when they are two cores, towards 2 when they share one (SMT siblings, or an
//     overcommitted host).
// Seen so far: 85-100 ns and 1.0 (two cores, the fast state), 320-450 ns and 1.0-1.1 (two cores
// far apart), 70-115 ns and 1.4 (one core shared). Prints one line; --json for a JSON object.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <thread>
#include <vector>

#include "bench_inputs.h"
#include "fitconnect/fitconnect.h"

#if defined(__linux__)
#include <pthread.h>
#include <sched.h>
#endif

namespace {

bool pin_to(int cpu) {
#if defined(__linux__)
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
#else
  (void)cpu;
  return false;
#endif
}

/// Median of five runs of `rounds` round trips of one cache line between CPU 0 and CPU 1, in ns
/// per round trip; negative when the threads cannot be pinned. Both threads are pinned before the
/// first round trip: unpinned on one CPU, every trip would wait for a time slice, for minutes.
double round_trip_ns(int rounds) {
  std::vector<double> runs;
  for (int run = 0; run < 5; ++run) {
    alignas(64) static std::atomic<int> turn{0};
    turn.store(0);
    std::atomic<int> other_pinned{0};  // 1 pinned, -1 not
    std::atomic<bool> stop{false};
    const bool here = pin_to(0);
    std::thread other([&] {
      other_pinned.store(pin_to(1) ? 1 : -1);
      for (int i = 0; i < rounds; ++i) {
        while (turn.load(std::memory_order_acquire) != 2 * i + 1)
          if (stop.load(std::memory_order_relaxed)) return;
        turn.store(2 * i + 2, std::memory_order_release);
      }
    });
    while (other_pinned.load() == 0) std::this_thread::yield();
    if (!here || other_pinned.load() < 0) {
      stop.store(true);
      other.join();
      return -1.0;
    }
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < rounds; ++i) {
      turn.store(2 * i + 1, std::memory_order_release);
      while (turn.load(std::memory_order_acquire) != 2 * i + 2) {
      }
    }
    const double ns =
        std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count();
    other.join();
    runs.push_back(ns / rounds);
  }
  std::sort(runs.begin(), runs.end());
  return runs[runs.size() / 2];
}

/// One reconstruction on the calling thread (Options::threads = 1) of a noisy circle of 2,000
/// samples, the visit loop's own mix of work (a synthetic loop missed the slowdown of two vCPUs
/// on one core: latency-bound work shares a core well): its seconds.
double compute_seconds() {
  static const std::vector<fitconnect::Point> points =
      fitconnect::bench::make_case("noisy-circle", 2000, 1);
  fitconnect::Options options;
  options.threads = 1;
  const auto start = std::chrono::steady_clock::now();
  const fitconnect::Result result = fitconnect::reconstruct(points, options);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (result.curves.empty()) std::puts("machine_state: no curve (unexpected)");
  return s;
}

/// The reconstruction on both CPUs at once, over it on CPU 0 alone (best of three each).
double shared_slowdown() {
  double alone = 1e9, together = 1e9;
  for (int run = 0; run < 3; ++run) {
    pin_to(0);
    alone = std::min(alone, compute_seconds());
    double other_s = 0.0;
    std::thread other([&] {
      pin_to(1);
      other_s = compute_seconds();
    });
    const double mine = compute_seconds();
    other.join();
    together = std::min(together, std::max(mine, other_s));
  }
  return together / alone;
}

}  // namespace

int main(int argc, char** argv) {
  const bool json = argc > 1 && std::strcmp(argv[1], "--json") == 0;
  if (argc > 1 && !json) {
    std::fprintf(stderr,
                 "usage: machine_state [--json]\n"
                 "  the round trip of a cache line between CPU 0 and CPU 1 (ns) and the slowdown\n"
                 "  of a one-thread reconstruction run on both at once (1.0: two cores;\n"
                 "  towards 2: one core shared)\n");
    return 2;
  }
  if (std::thread::hardware_concurrency() < 2) {
    std::puts(json ? "{\"cpus\": 1}" : "machine_state: one CPU, nothing to compare");
    return 0;
  }
  const double trip = round_trip_ns(200'000);
  const double slowdown = shared_slowdown();
  if (json)
    std::printf("{\"round_trip_ns\": %.0f, \"shared_slowdown\": %.2f}\n", trip, slowdown);
  else
    std::printf(
        "machine_state: cache-line round trip CPU 0-1 %.0f ns, both CPUs busy %.2fx slower\n",
        trip, slowdown);
  return 0;
}
