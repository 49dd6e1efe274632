// Large arrays on transparent huge pages. A run over 10^6 samples first touches some 140,000
// fresh 4 KB pages, and on this kind of virtual machine each such page fault costs about 5 µs
// (0.7 s of a 4.6 s run; docs/performance.md, eighth round). Linux in its THP "madvise" mode
// (Debian's default) backs memory with 2 MB pages only where the program asks for it, before the
// memory is first touched: large_vector() reserves a buffer, asks, and only then fills it.
#pragma once

#include <cstddef>
#include <vector>

namespace fitconnect::detail {

/// Buffers smaller than this are left alone (they hold no whole huge page). From 2 MB, not 4: an
/// array of 10^6 indices (4,000,000 bytes) then gets one, 500 faults fewer (docs/performance.md,
/// eleventh round).
inline constexpr std::size_t kHugePageMinBytes = std::size_t{2} << 20;

/// Asks the kernel to back the whole 2 MB pages inside [p, p + bytes) with huge pages. Advice
/// only: it takes effect for pages not yet touched, does nothing below kHugePageMinBytes, off
/// Linux, or inside the heap reserve_heap() advised already, and never fails.
void advise_huge_pages(const void* p, std::size_t bytes);

/// Buffers from this size are faulted in on two cores before they are filled.
inline constexpr std::size_t kFaultInParallelBytes = std::size_t{16} << 20;

/// Maps the pages of [p, p + bytes) as a write would, without writing, half of them on a second
/// thread, so that the caller's fill finds them mapped: a fresh 2 MB page costs up to ~3 ms on
/// this kind of virtual machine (docs/performance.md, eighteenth round), and the two vCPUs take
/// their faults side by side. Best effort: does nothing below kFaultInParallelBytes, on one core,
/// inside a ParallelFaultsScope(false), without a thread to be had, or off Linux.
void fault_in_parallel(void* p, std::size_t bytes);

/// While it lives, fault_in_parallel() on this thread may use a second thread or not:
/// reconstruct() holds one from Options::threads, so that one thread asked means one thread.
class ParallelFaultsScope {
 public:
  explicit ParallelFaultsScope(bool allowed);
  ~ParallelFaultsScope();
  ParallelFaultsScope(const ParallelFaultsScope&) = delete;
  ParallelFaultsScope& operator=(const ParallelFaultsScope&) = delete;

 private:
  bool previous_;
};

/// std::vector<T>(n, fill...) whose buffer, when it is large, is advised before it is filled (and,
/// from kFaultInParallelBytes, faulted in on two cores).
template <class T, class... Fill>
std::vector<T> large_vector(std::size_t n, const Fill&... fill) {
  std::vector<T> v;
  if (n >= kHugePageMinBytes / sizeof(T)) {
    v.reserve(n);
    advise_huge_pages(v.data(), n * sizeof(T));
    fault_in_parallel(v.data(), n * sizeof(T));
  }
  v.resize(n, fill...);
  return v;
}

}  // namespace fitconnect::detail
