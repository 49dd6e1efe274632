// A minimal deterministic parallel loop: [0, n) cut into contiguous chunks, one per thread. Only
// for work items that are independent of each other, so results never depend on the thread count.
#pragma once

#include <algorithm>
#include <cstddef>
#include <thread>
#include <vector>

namespace fitconnect::detail {

/// The thread count for Options::threads (0 = all cores).
/// The core count is read once per process: std::thread::hardware_concurrency() reads /sys on
/// every call (6.7 µs here, a fifth of a 20-sample reconstruction; docs/performance.md, eleventh
/// round).
inline unsigned resolve_threads(unsigned requested) {
  if (requested > 0) return requested;
  static const unsigned cores = [] {
    const unsigned hw = std::thread::hardware_concurrency();
    return hw > 0 ? hw : 1;
  }();
  return cores;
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
  for (std::size_t i = 1; i < t; ++i) {
    const std::size_t b = i * chunk, e = std::min(n, b + chunk);
    if (b < e) pool.emplace_back([&body, b, e] { body(b, e); });
  }
  body(std::size_t{0}, std::min(n, chunk));
  for (auto& th : pool) th.join();
}

}  // namespace fitconnect::detail
