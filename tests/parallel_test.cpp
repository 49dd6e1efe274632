// The parallel helpers (src/core/parallel.h): parallel_for covers its range exactly once in
// disjoint chunks whatever the thread count, and leave_cpu() moves a new thread off its
// spawner's CPU and gives it back its full CPU set (Linux; skipped where there is one CPU).
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

#include "core/parallel.h"

#if defined(__linux__)
#include <sched.h>
#endif

using namespace fitconnect::detail;

namespace {

TEST(ParallelFor, CoversTheRangeOnceInDisjointChunks) {
  for (const unsigned threads : {1u, 2u, 3u, 8u}) {
    for (const std::size_t n : {std::size_t{0}, std::size_t{5}, std::size_t{8191},
                                std::size_t{8192}, std::size_t{100003}}) {
      std::vector<std::atomic<int>> seen(n);
      std::atomic<int> calls{0};
      parallel_for(
          n, threads,
          [&](std::size_t begin, std::size_t end) {
            ASSERT_LE(begin, end);
            ASSERT_LE(end, n);
            ++calls;
            for (std::size_t i = begin; i < end; ++i) ++seen[i];
          },
          4096);
      for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(seen[i].load(), 1) << i << " of " << n;
      EXPECT_LE(calls.load(), static_cast<int>(std::max(1u, threads)));
      if (threads == 1 || n < 2 * 4096) {
        EXPECT_EQ(calls.load(), 1) << n;
      }
    }
  }
}

#if defined(__linux__)
TEST(UsableCpus, CountsTheAffinityMaskNotTheCpusOnline) {
  EXPECT_GE(usable_cpus(), 1u);
  EXPECT_EQ(resolve_threads(0), usable_cpus());  // nothing changed this process's mask
  EXPECT_EQ(resolve_threads(3), 3u);
  // A thread pinned to one CPU (as `taskset -c N` pins a process) may use that one only.
  unsigned pinned = 0;
  bool set = false;
  std::thread([&] {
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(sched_getcpu(), &one);
    set = sched_setaffinity(0, sizeof one, &one) == 0;
    pinned = usable_cpus();
  }).join();
  if (!set) GTEST_SKIP() << "sched_setaffinity refused here";
  EXPECT_EQ(pinned, 1u);
}

TEST(LeaveCpu, MovesANewThreadOffTheSpawnersCpuAndRestoresItsCpuSet) {
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  ASSERT_EQ(sched_getaffinity(0, sizeof allowed, &allowed), 0);
  if (CPU_COUNT(&allowed) < 2) GTEST_SKIP() << "one CPU allowed: nowhere to move to";
  // Up to three tries: the load balancer may move a thread at any moment (it might even move it
  // back between leave_cpu()'s return and the check). Without leave_cpu() every try fails: the
  // thread is first pinned to the spawner's CPU, then unpinned, and stays where it is.
  int moved = 0;
  for (int attempt = 0; attempt < 3 && moved == 0; ++attempt) {
    const int spawner = current_cpu();
    ASSERT_GE(spawner, 0);
    bool restored = false;
    int after = -1;
    std::thread worker([&] {
      cpu_set_t only;
      CPU_ZERO(&only);
      CPU_SET(spawner, &only);
      if (sched_setaffinity(0, sizeof only, &only) != 0) return;
      if (sched_setaffinity(0, sizeof allowed, &allowed) != 0) return;
      leave_cpu(spawner);
      after = sched_getcpu();
      cpu_set_t now;
      CPU_ZERO(&now);
      restored = sched_getaffinity(0, sizeof now, &now) == 0 && CPU_EQUAL(&now, &allowed);
    });
    worker.join();
    EXPECT_TRUE(restored) << "the worker's CPU set was not given back";
    if (after >= 0 && after != spawner) ++moved;
  }
  EXPECT_EQ(moved, 1) << "leave_cpu() left the worker on its spawner's CPU in three tries";
}

TEST(LeaveCpu, LeavesAThreadElsewhereAlone) {
  // A thread not on the given CPU (or given none) keeps its CPU set and is not pinned.
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  ASSERT_EQ(sched_getaffinity(0, sizeof allowed, &allowed), 0);
  std::thread worker([&] {
    leave_cpu(-1);
    const int here = sched_getcpu();
    leave_cpu(here + 1 < CPU_SETSIZE ? here + 1 : here - 1);
    cpu_set_t now;
    CPU_ZERO(&now);
    ASSERT_EQ(sched_getaffinity(0, sizeof now, &now), 0);
    EXPECT_TRUE(CPU_EQUAL(&now, &allowed));
  });
  worker.join();
}
#endif

}  // namespace
