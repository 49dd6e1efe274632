#include "core/tile_phase.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>

#include "core/parallel.h"
#include "fitconnect/errors.h"

namespace fitconnect::detail {

bool TileFrontier::may_grow(ConnectState& st, std::uint32_t p, std::size_t k) {
  if (k + 1 > st.size()) return false;  // the tile holds fewer than k others
  // The tile's index is a view of the whole one: its lists end before the first sample of
  // another tile, so K(p) may grow to k where that list holds k.
  GrowingNeighbors& knn = st.knn[p];
  knn.ensure_cached(st.index, p, k);
  return knn.cached().size() >= k;
}

namespace {

/// Everything of one tile that the tile phase keeps, moved into the whole state `st`.
struct TileRun {
  ConnectCounters counters;
  std::uint64_t passes = 0;
  std::uint64_t deferred = 0;
  bool cap_hit = false;
};

/// Reconstructs tile t on its own and copies its per-sample records into st (the tile's range
/// only); the records shared between tiles (R(q)'s pool, U, the woken termini) under `shared`.
TileRun run_tile(ConnectState& st, const SpatialOrder& order, const TiledOrder& tiled,
                 std::size_t t, std::uint64_t max_passes, std::uint64_t max_operations,
                 std::mutex& shared) {
  const std::uint32_t b = order.tile_start[t], e = order.tile_end(t);
  const std::size_t m = e - b;
  // The tile's order, its samples by the rank that orders them in the whole input: the tiled
  // visit order's keys of this tile, which are [b, e) (make_tiled_visit_order()).
  std::vector<std::uint32_t> lunrank(m), lrank(m);
  for (std::uint32_t k = 0; k < m; ++k) {
    lrank[k] = tiled.key[b + k] - b;
    lunrank[k] = tiled.unkey[b + k] - b;
  }
  const NeighborIndex index(st.index, b, m);
  ConnectState ts(index, make_schedule(Schedule::reference, m, max_passes, lrank, lunrank), lrank,
                  lunrank);
  ts.bound_open_ends = st.bound_open_ends;
  ts.remove_fit_outliers = st.remove_fit_outliers;
  ts.reject_noisier_end_fits = st.reject_noisier_end_fits;
  ts.spare_clean_curves = st.spare_clean_curves;
  TileFrontier frontier(m);
  ts.frontier = &frontier;
  prefetch_neighbours(ts, 1);
  run_visit_loop(ts, {}, max_operations);

  TileRun run;
  run.counters = ts.counters;
  run.passes = ts.pending->passes() - (ts.counters.stalled ? 1 : 0);
  run.cap_hit = ts.pending->cap_hit();
  auto global = [b](std::uint32_t i) { return i == kNone ? kNone : b + i; };
  for (std::uint32_t i = 0; i < m; ++i) {
    const std::uint32_t g = b + i;
    st.state[g] = ts.state[i];
    st.links[g] = {global(ts.links[i][0]), global(ts.links[i][1])};
    PointFit& f = st.fit[g];
    f = std::move(ts.fit[i]);
    for (std::uint32_t& q : f.side.all()) q += b;
    if (f.last_neighbour != static_cast<std::uint32_t>(-1)) f.last_neighbour += b;
    // K(p) grew only by neighbours the whole input's K(p) shares: the same list, renumbered.
    // What the tile's cache holds beyond it may not be, and is left out.
    const auto list = ts.knn[i].list();
    if (list.size() <= kPrefetched) {
      const std::span<std::uint32_t> slot(st.prefetched.data() + kPrefetched * g, list.size());
      for (std::size_t j = 0; j < list.size(); ++j) slot[j] = b + list[j];
      if (!list.empty()) st.knn[g].borrow_as_list(slot);
    } else {
      std::vector<std::uint32_t> whole(list.size());
      for (std::size_t j = 0; j < list.size(); ++j) whole[j] = b + list[j];
      st.knn[g].assign(std::move(whole));
    }
    st.waits_at_bound[g] = ts.waits_at_bound[i];
    if (!ts.clean_fixed.empty() && ts.clean_fixed[i]) st.clean_fixed[g] = 1;
    run.deferred += is_pending(ts.state[i]) ? 1 : 0;
  }
  const std::lock_guard lock(shared);
  st.clean_fixed_count += ts.clean_fixed_count;
  st.local_clean_found += ts.local_clean_found;
  // R(q) of a sample of this tile holds samples of this tile only, in the tile's order of
  // insertion: the order of tiles merged does not change any list.
  for (std::uint32_t q = 0; q < m; ++q)
    ts.referrers.for_each(q, [&](std::uint32_t r) { st.referrers.add(b + q, b + r); });
  for (std::uint32_t i = 0; i < m; ++i)
    if (!is_pending(ts.state[i])) st.pending->erase(b + i);
  for (const auto& [terminus, end] : ts.woken_by) st.woken_by[b + terminus] = b + end;
  return run;
}

}  // namespace

TilePhaseCounters run_tile_phase(ConnectState& st, const SpatialOrder& order,
                                 const TiledOrder& tiled, unsigned threads,
                                 std::uint64_t max_passes, std::uint64_t max_operations,
                                 const std::function<void(double)>& progress) {
  const std::size_t tiles = order.tile_start.size();
  st.prefetched = large_vector<std::uint32_t>(kPrefetched * st.size());
  // The tiles set their clean fixed points' bytes concurrently (each its own): allocated here.
  if (st.spare_clean_curves) st.clean_fixed.assign(st.size(), 0);
  std::atomic<std::size_t> next{0};
  std::mutex shared;
  TilePhaseCounters out;
  ConnectCounters sums;
  std::size_t settled = 0;
  // The first failure by tile number, so that the error does not depend on the threads.
  std::size_t failed_tile = tiles;
  std::exception_ptr failure;
  std::atomic<bool> stop{false};
  bool over_limit = false;
  std::exception_ptr interrupted;  // thrown by the progress callback
  auto work = [&](bool on_caller) {
    while (!stop.load(std::memory_order_relaxed)) {
      const std::size_t t = next.fetch_add(1);
      if (t >= tiles) return;
      try {
        const TileRun run = run_tile(st, order, tiled, t, max_passes, max_operations, shared);
        const std::lock_guard lock(shared);
        sums.visits += run.counters.visits;
        sums.fits += run.counters.fits;
        sums.operations += run.counters.operations;
        out.passes = std::max(out.passes, run.passes);
        out.deferred += run.deferred;
        out.cap_hit |= run.cap_hit;
        settled += order.tile_end(t) - order.tile_start[t] - run.deferred;
        if (max_operations > 0 && sums.operations > max_operations) stop = true;
      } catch (const LimitExceeded&) {  // reported below for the whole input
        const std::lock_guard lock(shared);
        over_limit = true;
        stop = true;
      } catch (...) {
        const std::lock_guard lock(shared);
        if (t < failed_tile) {
          failed_tile = t;
          failure = std::current_exception();
        }
        stop = true;
      }
      if (on_caller && progress) {
        std::size_t now;
        {
          const std::lock_guard lock(shared);
          now = settled;
        }
        // A caller may stop a run by throwing from its progress callback: the other threads
        // stop after their tile, and the exception goes on once they are joined.
        try {
          progress(static_cast<double>(now) /
                   static_cast<double>(std::max<std::size_t>(st.size(), 1)));
        } catch (...) {
          const std::lock_guard lock(shared);
          if (!interrupted) interrupted = std::current_exception();
          stop = true;
        }
      }
    }
  };
  std::vector<std::thread> pool;
  const std::size_t helpers = std::min<std::size_t>(threads, tiles) - 1;
  const int cpu = current_cpu();
  for (std::size_t i = 0; i < helpers; ++i) {
    try {
      pool.emplace_back([&work, cpu] {
        leave_cpu(cpu);
        work(false);
      });
    } catch (const std::system_error&) {
      break;  // no thread to be had: fewer threads do the same work, with the same result
    }
  }
  work(true);
  for (auto& th : pool) th.join();
  if (interrupted) std::rethrow_exception(interrupted);
  if (failure) std::rethrow_exception(failure);
  // Whether the limit is passed does not depend on the threads (a tile alone, or all of them
  // together, fit more points than it allows); how far each tile got does, so it is not said.
  if (over_limit || (max_operations > 0 && sums.operations > max_operations))
    throw LimitExceeded(
        "fitconnect: stopped while the " + std::to_string(st.size()) +
        " samples were being reconstructed tile by tile (before the passes over all of them), "
        "over the work limit of " +
        std::to_string(max_operations) +
        " (Options::max_operations, --max-work). Inputs that are not samples of curves (filled "
        "areas, grids) make the neighbourhoods grow without end; raise the limit, or try "
        "--method hnn-crust");
  st.counters.visits = sums.visits;
  st.counters.fits = sums.fits;
  st.counters.operations = sums.operations;
  check_invariants(st, "the tile phase");
  return out;
}

}  // namespace fitconnect::detail
