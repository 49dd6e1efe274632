#include "core/huge_pages.h"

#include <algorithm>
#include <atomic>
#include <climits>
#include <cstdint>
#include <cstdlib>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

#include "core/parallel.h"
#include "fitconnect/fitconnect.h"

#if defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#endif
#if defined(__linux__) && defined(__GLIBC__) && defined(MADV_HUGEPAGE)
#include <malloc.h>
#include <pthread.h>
#include <sched.h>
#include <unistd.h>
#define FITCONNECT_RESERVE_HEAP 1
#endif

namespace fitconnect::detail {

namespace {
/// The 2 MB pages reserve_heap() advised, [begin, end); both 0 until it has.
std::atomic<std::uintptr_t> advised_heap_begin{0}, advised_heap_end{0};
}  // namespace

void advise_huge_pages(const void* p, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (p == nullptr || bytes < kHugePageMinBytes) return;
  constexpr std::uintptr_t huge = std::uintptr_t{2} << 20;
  const auto begin = (reinterpret_cast<std::uintptr_t>(p) + huge - 1) & ~(huge - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(huge - 1);
  // Inside the reserved heap the advice is given already. madvise(MADV_HUGEPAGE) takes the
  // process's memory map for writing, so it would also wait for the background population's
  // current page (up to ~3 ms): at 10^6 samples the prepare phase took 90-140 ms instead of 45.
  if (begin >= advised_heap_begin.load(std::memory_order_relaxed) &&
      end <= advised_heap_end.load(std::memory_order_relaxed))
    return;
  if (end > begin)  // the result is ignored: without huge pages the memory works as before
    (void)madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)p;
  (void)bytes;
#endif
}

namespace {
thread_local bool parallel_faults_allowed = true;
}  // namespace

ParallelFaultsScope::ParallelFaultsScope(bool allowed) : previous_(parallel_faults_allowed) {
  parallel_faults_allowed = allowed;
}
ParallelFaultsScope::~ParallelFaultsScope() { parallel_faults_allowed = previous_; }

void fault_in_parallel(void* p, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
  if (p == nullptr || bytes < kFaultInParallelBytes || !parallel_faults_allowed ||
      resolve_threads(0) < 2)
    return;
  const long page_size = sysconf(_SC_PAGESIZE);
  if (page_size <= 0) return;
  const auto page = static_cast<std::uintptr_t>(page_size);
  const auto begin = (reinterpret_cast<std::uintptr_t>(p) + page - 1) & ~(page - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(page - 1);
  // Split on a 2 MB boundary, so that no huge page is faulted from both sides.
  constexpr std::uintptr_t huge = std::uintptr_t{2} << 20;
  const auto middle = std::clamp((begin + (end - begin) / 2) & ~(huge - 1), begin, end);
  auto populate = [](std::uintptr_t from, std::uintptr_t to) {
    if (to > from) (void)madvise(reinterpret_cast<void*>(from), to - from, MADV_POPULATE_WRITE);
  };
  try {
    std::thread other([&populate, middle, end, cpu = current_cpu()] {
      leave_cpu(cpu);
      populate(middle, end);
    });
    populate(begin, middle);
    other.join();
  } catch (const std::system_error&) {
    // No thread to be had: the fill faults the pages in, as without this.
  }
#else
  (void)p;
  (void)bytes;
#endif
}

}  // namespace fitconnect::detail

namespace fitconnect {

#if FITCONNECT_RESERVE_HEAP && defined(MADV_POPULATE_WRITE)
namespace {

/// Faults in [begin, end) one 2 MB page at a time on a thread of idle priority, so that the run
/// finds its memory ready. On this kind of virtual machine the first write to memory the host
/// has not yet backed costs about 1.4 ms per MB even on huge pages (0.06 ms on memory it has),
/// 0.5 s of a 10^6-sample run on one core while the other is mostly idle (docs/performance.md,
/// eighteenth round). MADV_POPULATE_WRITE maps the pages as a write would but writes nothing,
/// so it may run alongside the allocations that use the same pages; SCHED_IDLE lets it take only
/// time no other thread of the machine wants. Best effort: stops at the first refusal.
void populate_in_background(std::uintptr_t begin, std::uintptr_t end) {
  constexpr std::uintptr_t huge = std::uintptr_t{2} << 20;
  try {
    std::thread([begin, end, huge] {
      sched_param idle{};
      (void)pthread_setschedparam(pthread_self(), SCHED_IDLE, &idle);
      for (auto p = begin; p < end; p += huge)
        if (madvise(reinterpret_cast<void*>(p), std::min(huge, end - p), MADV_POPULATE_WRITE) != 0)
          return;
    }).detach();
  } catch (const std::system_error&) {
    // No thread to be had: the run faults the pages in itself, as without this.
  }
}

}  // namespace
#endif

std::size_t reserve_heap(std::size_t points) {
#if FITCONNECT_RESERVE_HEAP
  constexpr std::size_t huge = std::size_t{2} << 20;
  // Peak use is 340-440 bytes per sample at 10^6 and up to 1.4 KB on the noisiest paper files;
  // address space reserved beyond what a run touches costs nothing.
  constexpr std::size_t kBytesPerPoint = 1024;
  constexpr std::size_t kFloor = std::size_t{16} << 20, kCap = std::size_t{1} << 30;
  constexpr int kLargestHeapBlock = 32 << 20;  // glibc's ceiling for M_MMAP_THRESHOLD (64-bit)
  constexpr int kDefaultTopPad = 128 << 10;    // glibc's default M_TOP_PAD
  // A first huge page costs 0.1-0.15 ms to clear, more than the few 4 KB pages a run over fewer
  // samples touches (measured: 22-157 samples 0.02-0.14 ms slower, 263-2512 faster).
  constexpr std::size_t kWorthIt = 256;
  if (points < kWorthIt) return 0;
  const std::size_t bytes = points * kBytesPerPoint + kFloor;
  const std::size_t want = std::min(kCap, (bytes + huge - 1) & ~(huge - 1));

  static std::mutex mutex;  // the calls below read and change process-wide malloc state
  // The fillers stay allocated and reachable to the end (never destroyed, so no leak checker
  // sees them lost at exit); they are never touched beyond their headers.
  static auto* const fillers = new std::vector<void*>;
  const std::lock_guard lock(mutex);
  // Enough free heap already (an earlier call): nothing to grow. Three quarters of `want` count
  // as enough: a run leaves a little of the reserve allocated (scratch buffers kept per thread,
  // the caller's results), and growing again for that put the next run's memory, past the
  // filler below, on fresh pages (a 2 MB page to clear, 0.1-3.4 ms measured) and added `want` of
  // address space, two or three times in 50 runs of a paper file.
  if (mallinfo2().keepcost >= want - want / 4) return 0;
  // Blocks up to 32 MB come from the heap, not from mappings of their own (4 KB pages); freed
  // memory stays in the heap up to the reservation instead of going back to the system.
  if (mallopt(M_MMAP_THRESHOLD, kLargestHeapBlock) != 1 ||
      mallopt(M_TRIM_THRESHOLD, static_cast<int>(std::min<std::size_t>(2 * want, INT_MAX))) != 1)
    return 0;
  // Grow the heap now, by `want` at once: a block larger than all free memory cannot be served
  // from it, so malloc extends the heap by the block plus the top pad. Freed, it returns to the
  // top of the heap, untouched but for a header at its start.
  (void)mallopt(M_TOP_PAD, static_cast<int>(want));
  const std::size_t free_bytes = mallinfo2().fordblks;
  auto* const before = static_cast<char*>(sbrk(0));
  void* const block = std::malloc(free_bytes + (std::size_t{64} << 10));
  auto* const after = static_cast<char*>(sbrk(0));
  // The whole 2 MB pages of the growth, and the stretch below the first of them where the freed
  // block (and so the heap's free top) will start.
  const auto start = reinterpret_cast<std::uintptr_t>(block);
  const auto begin = (reinterpret_cast<std::uintptr_t>(before) + huge - 1) & ~(huge - 1);
  const auto end = reinterpret_cast<std::uintptr_t>(after) & ~(huge - 1);
  const std::size_t gap = begin > start ? begin - start : 0;
  const bool grown = block != nullptr && after > before && end > begin;
  std::free(block);
  (void)mallopt(M_TOP_PAD, kDefaultTopPad);
  // Not grown by brk (another thread's arena, an allocator that is not glibc's, a sanitizer's):
  // leave everything else as it is.
  if (!grown) return 0;
  if (madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE) != 0) return 0;
  detail::advised_heap_begin.store(begin, std::memory_order_relaxed);
  detail::advised_heap_end.store(end, std::memory_order_relaxed);
  // Fill the gap below the first advised page with a block that stays allocated, so that the
  // next allocations start on a huge page. (Advised first: a 4 KB page touched inside a 2 MB
  // range, here the free top's header, keeps that range on 4 KB pages.)
  if (gap > 4096)
    if (void* filler = std::malloc(gap - 32)) fillers->push_back(filler);
#if defined(MADV_POPULATE_WRITE)
  // From 200,000 samples the first ~400 bytes per sample of the growth (a 10^6-sample run peaks
  // at 388-440) are faulted in ahead of use; below, the run reaches its memory before such a
  // thread gets far (measured: 10^5 samples no faster, 3 * 10^5 2-3 %, 10^6 10 %).
  constexpr std::size_t kPopulateFrom = 200'000, kPopulateBytesPerPoint = 400;
  if (points >= kPopulateFrom)
    populate_in_background(
        begin, begin + std::min(end - begin, (points * kPopulateBytesPerPoint + huge - 1) & ~(huge - 1)));
#endif
  return end - begin;
#else
  (void)points;
  return 0;
#endif
}

}  // namespace fitconnect
